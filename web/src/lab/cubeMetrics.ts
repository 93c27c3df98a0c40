// Quality metrics of a captured radiance cube map against a ground-truth one (both as
// six float RGBA faces, row-major; alpha of the captured one = coverage):
//   coverage      solid-angle fraction of covered texels: those whose value comes mostly
//                 (alpha >= 0.5) from captured images rather than from the ambient fill
//   logRmse       solid-angle-weighted RMSE of log radiance over covered texels, after
//                 the single global scale that minimises it (HDR from relative
//                 exposures is known up to scale); the scale is reported too
//   peakRatio     recovered radiance of the brightest 0.1% of ground-truth texels (by
//                 solid angle) over the truth, same scale
import { faceSolidAngles } from '../common/cubeMath';

export type CubeFaces = Float32Array[]; // 6 x (n * n * 4)

const luminance = (d: Float32Array, k: number) => 0.2126 * d[k]! + 0.7152 * d[k + 1]! + 0.0722 * d[k + 2]!;
const FLOOR = 1e-6; // radiance floor before taking logs (relative to the scene's mean)

export interface CubeQuality {
  coverage: number;
  logRmse: number;
  scale: number;
  peakRatio: number;
  peakTexels: number;
}

/** scale: use this scale instead of fitting one (the same scale for another texel set). */
export function compareCubes(captured: CubeFaces, truth: CubeFaces, n: number, { peakFraction = 0.001, minCoverage = 0.5, scale: givenScale = Number.NaN } = {}): CubeQuality {
  const omega = faceSolidAngles(n);
  let covered = 0;
  let total = 0;
  let sumW = 0;
  let sumDiff = 0;
  const logs: Array<{ w: number; d: number }> = [];
  for (let f = 0; f < 6; f++) {
    for (let t = 0; t < n * n; t++) {
      const w = omega[t]!;
      total += w;
      const k = t * 4;
      if (!(captured[f]![k + 3]! >= minCoverage)) continue;
      covered += w;
      // Per-channel log differences, averaged: colour errors count too.
      let d = 0;
      for (let c = 0; c < 3; c++) d += Math.log(Math.max(truth[f]![k + c]!, FLOOR)) - Math.log(Math.max(captured[f]![k + c]!, FLOOR));
      d /= 3;
      logs.push({ w, d });
      sumW += w;
      sumDiff += w * d;
    }
  }
  const logScale = Number.isFinite(givenScale) ? Math.log(givenScale) : sumW > 0 ? sumDiff / sumW : 0;
  let sq = 0;
  for (const { w, d } of logs) sq += w * (d - logScale) ** 2;
  const scale = Math.exp(logScale);
  // Peak: brightest texels of the truth covering peakFraction of the sphere.
  const texels: Array<{ f: number; t: number; l: number; w: number }> = [];
  for (let f = 0; f < 6; f++) for (let t = 0; t < n * n; t++) texels.push({ f, t, l: luminance(truth[f]!, t * 4), w: omega[t]! });
  texels.sort((a, b) => b.l - a.l);
  let acc = 0;
  let trueSum = 0;
  let gotSum = 0;
  let count = 0;
  for (const x of texels) {
    if (acc >= peakFraction * total) break;
    acc += x.w;
    trueSum += x.w * x.l;
    gotSum += x.w * luminance(captured[x.f]!, x.t * 4) * scale;
    count++;
  }
  return { coverage: covered / total, logRmse: sumW > 0 ? Math.sqrt(sq / sumW) : Number.NaN, scale, peakRatio: trueSum > 0 ? gotSum / trueSum : Number.NaN, peakTexels: count };
}

/** Solid-angle fraction of texels with any captured data (alpha above zero). */
export function coveredFraction(captured: CubeFaces, n: number): number {
  const omega = faceSolidAngles(n);
  let covered = 0;
  let total = 0;
  for (let f = 0; f < 6; f++) {
    for (let t = 0; t < n * n; t++) {
      total += omega[t]!;
      if (captured[f]![t * 4 + 3]! > 0) covered += omega[t]!;
    }
  }
  return covered / total;
}
