// Which light the object gets (thesis 3.3.5 and the spatial variation):
//   no built probe          the platform's light estimate in live AR when it gives one
//                           (WebXR light estimation), else a neutral static environment
//                           (the thesis's suggestion) kept at mid-grey for the exposure;
//   a probe becomes ready   cross-fade from that to captured over one second;
//   two or more built       the two nearest by horizontal distance, blended by inverse
//                           distance (Mantiuk-style grid, Meyer-style interpolation).
import type { Panorama } from '../common/panorama';
import type { GpuContext } from '../gpu/gpuContext';
import { EquirectToCubePass } from '../gpu/passes/equirectToCube';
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
  /** The platform's own light estimate (live AR: WebXR light estimation's SH), as a probe. */
  private platform: { cube: LayeredTarget; lighting: ProbeLighting; pass: ShToCubePass } | null = null;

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
   * replaces the static room; `mode = 'platform'` keeps it for comparison.
   */
  setPlatformSh(coefficients: ArrayLike<number>): void {
    const gl = this.gl;
    if (!this.platform) {
      const cube = createCubeTarget(gl, 32, gl.RGBA16F, 'platform light estimate', 6);
      const pass = new ShToCubePass(this.gpu);
      pass.run(coefficients, cube);
      this.platform = { cube, pass, lighting: this.ibl.process(cube, null) };
    } else {
      this.platform.pass.run(coefficients, this.platform.cube);
      this.platform.lighting = this.ibl.process(this.platform.cube, this.platform.lighting);
    }
  }

  get hasPlatformLight(): boolean {
    return this.platform !== null;
  }

  private clearPlatform(): void {
    if (!this.platform) return;
    this.ibl.release(this.platform.lighting);
    disposeTarget(this.gl, this.platform.cube);
    this.platform.pass.dispose();
    this.platform = null;
  }

  /** nowSeconds: the frame clock (the source's media time), which times the cross-fade. */
  choose(captured: ProbePipeline | null, objectPosition: readonly number[], exposureSeconds: number, nowSeconds: number): LightingChoice {
    const staticInput: LightingInput = { lighting: this.staticLighting, scale: 0.18 / (Math.max(exposureSeconds, 1e-9) * STATIC_MEAN) };
    const staticChoice = { a: staticInput, b: staticInput, mixB: 0, description: 'static neutral environment' };
    if (this.mode === 'static') return { ...staticChoice, description: 'static (chosen)' };
    // The platform's estimate, when there is one, stands in for the static room.
    const platformInput: LightingInput | null = this.platform ? { lighting: this.platform.lighting, scale: 1 } : null;
    if (this.mode === 'platform') return platformInput ? { a: platformInput, b: platformInput, mixB: 0, description: 'platform light estimate (chosen)' } : { ...staticChoice, description: 'static: the platform gives no light estimate' };
    const fallback = platformInput ? { a: platformInput, b: platformInput, mixB: 0, description: 'platform light estimate' } : staticChoice;
    if (!captured) return fallback;
    const lit = new Set(captured.litProbes());
    if (lit.size === 0) return { ...fallback, description: `${platformInput ? 'platform light estimate' : 'static'}: no probe built yet` };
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
