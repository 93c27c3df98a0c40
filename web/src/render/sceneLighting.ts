// Which light the object gets (thesis 3.3.5 and the spatial variation):
//   no built probe          the platform's light estimate in live AR when it gives one
//                           (WebXR light estimation: its reflection cube map once one has
//                           come, else its SH9), else a neutral static environment
//                           (the thesis's suggestion) kept at mid-grey for the exposure;
//   a probe becomes ready   cross-fade from that to captured over one second;
//   two or more built       the two nearest by horizontal distance, blended by inverse
//                           distance (Mantiuk-style grid, Meyer-style interpolation).
import type { Panorama } from '../common/panorama';
import type { GpuContext } from '../gpu/gpuContext';
import { EquirectToCubePass } from '../gpu/passes/equirectToCube';
import { PLATFORM_CUBE_FACE_PX, PlatformCubeCopyPass } from '../gpu/passes/platformCubeCopy';
import { ShToCubePass } from '../gpu/passes/shToCube';
import { createCubeTarget, disposeTarget, type LayeredTarget } from '../gpu/targets';
import type { IblProcessor, ProbeLighting } from '../ibl/iblProcessor';
import type { ProbePipeline } from '../ibl/probePipeline';
import type { LightingInput } from './objectRenderer';

export type LightingMode = 'captured' | 'static' | 'platform';

const STATIC_MEAN = 0.6; // mean radiance of the neutral environment below
const CROSSFADE_SECONDS = 1;

/** A neutral grey room: brighter above (1.0) than below (0.3), smooth, no colour. */
export function neutralPanorama(): Panorama {
  const w = 64;
  const h = 32;
  const rgba = new Float32Array(w * h * 4);
  for (let y = 0; y < h; y++) {
    const up = Math.cos(((y + 0.5) / h) * Math.PI); // +1 at the top
    const v = 0.65 + 0.35 * up;
    for (let x = 0; x < w; x++) rgba.set([v, v, v, 1], (y * w + x) * 4);
  }
  return { width: w, height: h, rgba };
}

export interface LightingChoice {
  a: LightingInput;
  b: LightingInput;
  mixB: number;
  description: string;
}

export class SceneLighting {
  private readonly staticCube: LayeredTarget;
  readonly staticLighting: ProbeLighting;
  private firstCapturedAt: number | null = null;
  mode: LightingMode = 'captured';
  /**
   * The platform's own light estimate (live AR: WebXR light estimation) as a probe: its
   * reflection cube map when one has come (`fromCube`), else a cube made from its SH9.
   */
  private platform: { cube: LayeredTarget; lighting: ProbeLighting | null; shPass: ShToCubePass; copyPass: PlatformCubeCopyPass | null; fromCube: boolean } | null = null;

  /** The platform's last SH9 (27 floats), for when its cube is taken back. */
  private lastSh: Float32Array | null = null;
  private readonly gl: WebGL2RenderingContext;

  constructor(
    private readonly gpu: GpuContext,
    private readonly ibl: IblProcessor,
  ) {
    const gl = gpu.gl;
    this.gl = gl;
    this.staticCube = createCubeTarget(gl, 32, gl.RGBA16F, 'static environment', 6);
    const pass = new EquirectToCubePass(gpu, neutralPanorama());
    pass.run(this.staticCube);
    pass.dispose();
    this.staticLighting = ibl.process(this.staticCube, null);
  }

  /** The split-sum BRDF lookup of the context's IBL processor. */
  get brdfLut(): WebGLTexture {
    return this.ibl.brdfLut;
  }

  reset(): void {
    this.firstCapturedAt = null;
    this.clearPlatform();
  }

  /**
   * The platform's light estimate as 9 SH radiance coefficients (27 floats): a 32-texel
   * radiance cube from them, prefiltered like a captured probe. Until a probe is built it
   * replaces the static room; `mode = 'platform'` keeps it for comparison. Once the
   * platform's reflection cube stands (setPlatformReflection) the SH waits behind it.
   */
  setPlatformSh(coefficients: ArrayLike<number>): void {
    this.lastSh = Float32Array.from(coefficients);
    const platform = this.platformTargets();
    if (platform.fromCube) return;
    platform.shPass.run(coefficients, platform.cube);
    platform.lighting = this.ibl.process(platform.cube, platform.lighting);
  }

  /**
   * The platform's reflection cube map (WebXR getReflectionCubeMap, a cube texture of this
   * context, sRGB8 or RGBA16F) as the light before the first probe, copied rotated into the
   * capture's space (probeFromCapture: 3 x 3, column-major) and prefiltered like a probe:
   * the whole sphere at the cube's detail (16 px a face in Chrome) where SH9 gives only its
   * low orders. Its values are taken in the SH's units (scale 1), as three.js's
   * XREstimatedLight uses both. The main light is not added: the spec does not say whether
   * the cube holds it, and adding it could count it twice. null: back to the SH (the last
   * coefficients) where there is one.
   */
  setPlatformReflection(source: WebGLTexture | null, probeFromCapture: Float32Array): void {
    if (source === null) {
      if (!this.platform?.fromCube) return;
      this.platform.fromCube = false;
      if (this.lastSh) this.setPlatformSh(this.lastSh);
      else this.clearPlatform();
      return;
    }
    const platform = this.platformTargets();
    platform.copyPass ??= new PlatformCubeCopyPass(this.gpu);
    platform.copyPass.run(source, probeFromCapture, platform.cube);
    platform.lighting = this.ibl.process(platform.cube, platform.lighting);
    platform.fromCube = true;
  }

  private platformTargets(): NonNullable<SceneLighting['platform']> {
    if (!this.platform) {
      const cube = createCubeTarget(this.gl, PLATFORM_CUBE_FACE_PX, this.gl.RGBA16F, 'platform light estimate', 6);
      this.platform = { cube, shPass: new ShToCubePass(this.gpu), copyPass: null, fromCube: false, lighting: null };
    }
    return this.platform;
  }

  get hasPlatformLight(): boolean {
    return this.platform?.lighting != null;
  }

  private clearPlatform(): void {
    if (!this.platform) return;
    if (this.platform.lighting) this.ibl.release(this.platform.lighting);
    disposeTarget(this.gl, this.platform.cube);
    this.platform.shPass.dispose();
    this.platform.copyPass?.dispose();
    this.platform = null;
    this.lastSh = null;
  }

  /** nowSeconds: the frame clock (the source's media time), which times the cross-fade. */
  choose(captured: ProbePipeline | null, objectPosition: readonly number[], exposureSeconds: number, nowSeconds: number): LightingChoice {
    const staticInput: LightingInput = { lighting: this.staticLighting, scale: 0.18 / (Math.max(exposureSeconds, 1e-9) * STATIC_MEAN) };
    const staticChoice = { a: staticInput, b: staticInput, mixB: 0, description: 'static neutral environment' };
    if (this.mode === 'static') return { ...staticChoice, description: 'static (chosen)' };
    // The platform's estimate, when there is one, stands in for the static room.
    const platformInput: LightingInput | null = this.platform?.lighting ? { lighting: this.platform.lighting, scale: 1 } : null;
    const platformName = this.platform?.fromCube ? 'platform reflection cube' : 'platform light estimate';
    if (this.mode === 'platform') return platformInput ? { a: platformInput, b: platformInput, mixB: 0, description: `${platformName} (chosen)` } : { ...staticChoice, description: 'static: the platform gives no light estimate' };
    const fallback = platformInput ? { a: platformInput, b: platformInput, mixB: 0, description: platformName } : staticChoice;
    if (!captured) return fallback;
    const lit = new Set(captured.litProbes());
    if (lit.size === 0) return { ...fallback, description: `${platformInput ? platformName : 'static'}: no probe built yet` };
    const near = captured.nearestProbes(objectPosition[0]!, objectPosition[2]!, 8).filter((p) => lit.has(p.probe));
    if (near.length === 0) return fallback;
    this.firstCapturedAt ??= nowSeconds;
    const first = { lighting: captured.lightingOf(near[0]!.probe)!, scale: 1 };
    const fade = Math.min(1, (nowSeconds - this.firstCapturedAt) / CROSSFADE_SECONDS);
    if (fade < 1) return { a: fallback.a, b: first, mixB: fade, description: `fading in probe ${near[0]!.probe}` };
    if (near.length === 1) return { a: first, b: first, mixB: 0, description: `probe ${near[0]!.probe}` };
    const d0 = Math.max(near[0]!.horizontalDistance, 1e-3);
    const d1 = Math.max(near[1]!.horizontalDistance, 1e-3);
    const w0 = 1 / d0;
    const w1 = 1 / d1;
    return { a: first, b: { lighting: captured.lightingOf(near[1]!.probe)!, scale: 1 }, mixB: w1 / (w0 + w1), description: `probes ${near[0]!.probe} and ${near[1]!.probe} by inverse distance` };
  }

  dispose(): void {
    this.clearPlatform();
    this.ibl.release(this.staticLighting);
    disposeTarget(this.gl, this.staticCube);
  }
}
