// One probe's lighting read back to the CPU, for the exports and the three.js adapter: the
// radiance cube (RGB radiance, A data coverage), the prefiltered specular mip chain and
// what the numbers mean (where the probe is, how much of the sphere is data, the
// session's exposure scale). Reading stalls the GPU (six readPixels per level): it runs
// after a rebuild or on request, never per frame.
import { faceSolidAngles } from '../common/cubeMath';
import { levelRoughness } from '../common/specularLod';
import { readFaces } from '../gpu/targets';
import type { ProbePipeline } from '../ibl/probePipeline';
import type { CubeLevel } from './ktx2Cube';

/** What a radiance value means: how the session's exposure scale was found. */
export type ExposureScale =
  /** The frames carried exposure times: a value v gives a linear pixel of v x seconds (x ISO / 100). */
  | 'measured'
  /** Exposures solved from the pixels (a phone): v is relative, one scale for the whole session. */
  | 'estimated'
  /** Neither: every frame is taken at exposure 1 (relative radiance, the thesis's SDR case). */
  | 'unit';

export interface ProbeSnapshot {
  probe: number;
  /** The probe's grid cell centre, world metres (WebXR axes: y up). */
  centreMetres: [number, number, number];
  /** Builds of this probe so far. */
  builds: number;
  faceSize: number;
  /** Six faceSize^2 RGBA float faces (GL order and orientation): RGB radiance, A data coverage 0..1. */
  radiance: Float32Array[];
  /** The GGX-prefiltered specular cube's mips (mip k at roughness specularRoughness[k]), compact sources included. */
  specular: CubeLevel[];
  specularRoughness: number[];
  /** Solid-angle fraction of the sphere with any data (coverage > 0), and the solid-angle mean of coverage. */
  seenFraction: number;
  meanCoverage: number;
  exposure: {
    scale: ExposureScale;
    /** The last captured frame's exposure (its own, its estimate, or 1): radiance x this = the camera's linear pixel. */
    lastFrameSeconds: number;
  };
}

function coverageOf(faces: readonly Float32Array[], n: number): { seen: number; mean: number } {
  const w = faceSolidAngles(n);
  let seen = 0;
  let mean = 0;
  for (const f of faces) {
    for (let k = 0; k < n * n; k++) {
      const a = Math.min(Math.max(f[k * 4 + 3]!, 0), 1);
      if (a > 0) seen += w[k]!;
      mean += a * w[k]!;
    }
  }
  return { seen: seen / (4 * Math.PI), mean: mean / (4 * Math.PI) };
}

/** Probes whose lighting is published (lit), in the order they got it. */
export function exportableProbes(pipeline: ProbePipeline): number[] {
  return pipeline.litProbes().filter((p) => pipeline.capture.probeMaps(p)?.radiance);
}

export function exposureScaleOf(pipeline: ProbePipeline, sourceHasExposure: boolean): ExposureScale {
  if (sourceHasExposure) return 'measured';
  return pipeline.capture.radiometryState ? 'estimated' : 'unit';
}

/** Reads a lit probe's maps back (throws, naming the probe, when it has no published lighting). */
export function snapshotProbe(gl: WebGL2RenderingContext, pipeline: ProbePipeline, probe: number, exposure: ExposureScale): ProbeSnapshot {
  if (gl.isContextLost()) throw new Error('the WebGL context is lost: the probes can be read again once it is restored');
  const maps = pipeline.capture.probeMaps(probe);
  const lighting = pipeline.lightingOf(probe);
  if (!maps?.radiance || !lighting) throw new Error(`probe ${probe} has no lighting yet (it is built and prefiltered first)`);
  const n = maps.radiance.size;
  const radiance = readFaces(gl, maps.radiance);
  // The compact sources (a sun) baked back into each level: a reader has no lights.
  const specular: CubeLevel[] = pipeline.readSpecularLevels(probe) ?? [];
  const specularRoughness = specular.map((_, level) => levelRoughness(level, lighting.levels));
  const info = pipeline.capture.scheduler.probeInfo(probe);
  const c = coverageOf(radiance, n);
  return {
    probe,
    centreMetres: info ? [info.centre[0], info.centre[1], info.centre[2]] : [Number.NaN, Number.NaN, Number.NaN],
    builds: maps.builds,
    faceSize: n,
    radiance,
    specular,
    specularRoughness,
    seenFraction: c.seen,
    meanCoverage: c.mean,
    exposure: { scale: exposure, lastFrameSeconds: pipeline.capture.frameExposureSeconds },
  };
}
