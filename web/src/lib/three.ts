// The three.js adapter: a probe's captured lighting as a THREE.Texture for
// scene.environment, updated each time lumicap publishes new lighting for that probe.
//
//   const env = new LumicapEnvironment(lumicap, renderer, { follow: 'nearest', at: [0, 0] });
//   env.onChange = (texture) => (scene.environment = texture);
//
// Each update reads the probe back (Lumicap.readProbe), resamples it to a half-float
// equirectangular panorama in three.js's convention (export/equirect.ts) and runs three's
// own PMREMGenerator into one render target, so `texture` stays the same object across
// rebuilds (three.js caches PMREMs per texture and never refreshes a plain one).
// Works with a renderer that shares nothing with lumicap (its own context: the data
// crosses on the CPU) and with one that shares its context (Lumicap.create({ gl:
// renderer.getContext(), sharedContext: () => renderer.resetState() })).
import { DataTexture, EquirectangularReflectionMapping, HalfFloatType, LinearFilter, LinearSRGBColorSpace, PMREMGenerator, RGBAFormat, type Texture, type WebGLRenderTarget, type WebGLRenderer } from 'three';
import { toHalves } from '../common/half';
import { cubeToEquirect, flipRows } from '../export/equirect';
import type { Lumicap } from './lumicap';

export interface EnvironmentOptions {
  /** Which probe lights the scene: a probe id, or 'nearest' (to `at`, the object's world x, z in metres). */
  follow?: number | 'nearest';
  at?: readonly [number, number];
}

export class LumicapEnvironment {
  /** The half-float panorama (row 0 at the bottom, three.js's data texture order). Null before the first lighting. */
  equirect: DataTexture | null = null;
  /** The probe shown now (-1: none yet). */
  probe = -1;
  /** Called after each update with the PMREM texture to put in scene.environment. */
  onChange: ((texture: Texture) => void) | null = null;
  private readonly pmrem: PMREMGenerator;
  private target: WebGLRenderTarget | null = null;
  private readonly off: () => void;
  private readonly options: Required<EnvironmentOptions>;
  private disposed = false;

  constructor(
    private readonly lumicap: Lumicap,
    private readonly renderer: WebGLRenderer,
    options: EnvironmentOptions = {},
  ) {
    this.options = { follow: options.follow ?? 'nearest', at: options.at ?? [0, 0] };
    this.pmrem = new PMREMGenerator(renderer);
    // After the frame that published the lighting (a microtask): lumicap is then between
    // frames, so on a shared context three.js's PMREM never runs inside lumicap's passes.
    this.off = lumicap.on('lighting', ({ probe }) =>
      queueMicrotask(() => {
        if (!this.disposed && probe === this.wanted()) this.update(probe);
      }),
    );
  }

  /** The PMREM-filtered environment for scene.environment (null before the first lighting). */
  get texture(): Texture | null {
    return this.target?.texture ?? null;
  }

  /** Where the object stands now (world x, z, metres), for follow: 'nearest'. */
  setPosition(x: number, z: number): void {
    this.options.at = [x, z];
    const p = this.wanted();
    if (p !== null && p !== this.probe) this.update(p);
  }

  private wanted(): number | null {
    return this.options.follow === 'nearest' ? this.lumicap.nearestLitProbe(this.options.at[0], this.options.at[1]) : this.options.follow;
  }

  /** Reads a probe into the texture now (normally called for you on each new lighting). */
  update(probe: number): Texture {
    const s = this.lumicap.readProbe(probe);
    const w = 4 * s.faceSize;
    const h = 2 * s.faceSize;
    const halves = toHalves(flipRows(cubeToEquirect(s.radiance, s.faceSize, w, h), w, h));
    if (!this.equirect || this.equirect.image.width !== w) {
      this.equirect?.dispose();
      this.equirect = new DataTexture(halves, w, h, RGBAFormat, HalfFloatType);
      this.equirect.mapping = EquirectangularReflectionMapping;
      this.equirect.colorSpace = LinearSRGBColorSpace;
      this.equirect.magFilter = LinearFilter;
      this.equirect.minFilter = LinearFilter;
    } else {
      (this.equirect.image.data as Uint16Array).set(halves);
    }
    this.equirect.needsUpdate = true;
    // (@types/three names the reused target a cube target; three.js passes its own cube-UV target.)
    this.target = this.pmrem.fromEquirectangular(this.equirect, this.target as never);
    this.probe = probe;
    this.onChange?.(this.target.texture);
    return this.target.texture;
  }

  dispose(): void {
    this.disposed = true;
    this.off();
    this.equirect?.dispose();
    this.target?.dispose();
    this.pmrem.dispose();
  }
}
