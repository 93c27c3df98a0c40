// Which light the object gets (thesis 3.3.5 and the spatial variation):
//   no built probe          a neutral static environment (the thesis's suggestion),
//                           kept at mid-grey for the current exposure;
//   a probe becomes ready   cross-fade from static to captured over one second;
//   two or more built       the two nearest by horizontal distance, blended by inverse
//                           distance (Mantiuk-style grid, Meyer-style interpolation).
import type { CaptureEngine } from '../capture/captureEngine';
import { EquirectToCubePass } from '../gpu/passes/equirectToCube';
import { createCubeTarget, disposeTarget, type LayeredTarget } from '../gpu/targets';
import { IblProcessor, type ProbeLighting } from '../ibl/iblProcessor';
import type { LightingInput } from './objectRenderer';

export type LightingMode = 'captured' | 'static';

const STATIC_MEAN = 0.6; // mean radiance of the neutral environment below
const CROSSFADE_SECONDS = 1;

/** A neutral grey room: brighter above (1.0) than below (0.3), smooth, no colour. */
export function neutralPanorama(): { width: number; height: number; rgba: Float32Array } {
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

  constructor(
    private readonly gl: WebGL2RenderingContext,
    private readonly ibl: IblProcessor,
  ) {
    this.staticCube = createCubeTarget(gl, 32, gl.RGBA16F, 'static environment', 6);
    const pass = new EquirectToCubePass(gl, neutralPanorama());
    pass.run(this.staticCube);
    pass.dispose();
    this.staticLighting = ibl.process(this.staticCube, null);
  }

  reset(): void {
    this.firstCapturedAt = null;
  }

  choose(engine: CaptureEngine | null, objectPosition: readonly number[], exposureSeconds: number, nowSeconds: number): LightingChoice {
    const staticInput: LightingInput = { lighting: this.staticLighting, scale: 0.18 / (Math.max(exposureSeconds, 1e-9) * STATIC_MEAN) };
    const fallback = { a: staticInput, b: staticInput, mixB: 0, description: 'static neutral environment' };
    if (this.mode === 'static' || !engine) return { ...fallback, description: this.mode === 'static' ? 'static (chosen)' : fallback.description };
    const built = new Map(engine.builtProbes().filter((m) => m.lighting).map((m) => [m.probe, m]));
    if (built.size === 0) return { ...fallback, description: 'static: no probe built yet' };
    const near = engine.scheduler.nearestProbes(objectPosition[0]!, objectPosition[2]!, 8).filter((p) => built.has(p.probe));
    if (near.length === 0) return fallback;
    this.firstCapturedAt ??= nowSeconds;
    const first = { lighting: built.get(near[0]!.probe)!.lighting!, scale: 1 };
    const fade = Math.min(1, (nowSeconds - this.firstCapturedAt) / CROSSFADE_SECONDS);
    if (fade < 1) return { a: staticInput, b: first, mixB: fade, description: `fading in probe ${near[0]!.probe}` };
    if (near.length === 1) return { a: first, b: first, mixB: 0, description: `probe ${near[0]!.probe}` };
    const d0 = Math.max(near[0]!.horizontalDistance, 1e-3);
    const d1 = Math.max(near[1]!.horizontalDistance, 1e-3);
    const w0 = 1 / d0;
    const w1 = 1 / d1;
    return { a: first, b: { lighting: built.get(near[1]!.probe)!.lighting!, scale: 1 }, mixB: w1 / (w0 + w1), description: `probes ${near[0]!.probe} and ${near[1]!.probe} by inverse distance` };
  }

  dispose(): void {
    this.ibl.release(this.staticLighting);
    disposeTarget(this.gl, this.staticCube);
  }
}
