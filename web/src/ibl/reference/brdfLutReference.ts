// CPU reference of the split-sum BRDF lookup (gpu/passes/brdfLut.ts, shaders/passes/brdfLut.frag), the same
// Hammersley points and formulas, in float64.
import { hammersley } from '../../gpu/passes/ggxSamples';

export function brdfScaleBias(noV: number, perceptualRoughness: number, samples: number): [number, number] {
  const nov = Math.max(noV, 1e-4);
  const alpha = perceptualRoughness * perceptualRoughness;
  const v = [Math.sqrt(1 - nov * nov), 0, nov];
  const k = alpha / 2; // Smith-Schlick for IBL (Karis 2013)
  let a = 0;
  let b = 0;
  for (let i = 0; i < samples; i++) {
    const [u1, u2] = hammersley(i, samples);
    const phi = 2 * Math.PI * u1;
    const cosT = Math.sqrt((1 - u2) / (1 + (alpha * alpha - 1) * u2));
    const sinT = Math.sqrt(1 - cosT * cosT);
    // The shader's tangent frame for N = +Z: up = +X, tx = cross(up, N) = (0, -1, 0),
    // ty = cross(N, tx) = (1, 0, 0), so H = tx h.x + ty h.y + N h.z.
    const hx = sinT * Math.cos(phi);
    const hy = sinT * Math.sin(phi);
    const h = [hy, -hx, cosT];
    const voh = v[0]! * h[0]! + v[1]! * h[1]! + v[2]! * h[2]!;
    const l = [2 * voh * h[0]! - v[0]!, 2 * voh * h[1]! - v[1]!, 2 * voh * h[2]! - v[2]!];
    const nol = Math.max(l[2]!, 0);
    const noh = Math.max(h[2]!, 0);
    if (nol > 0) {
      const gv = nov / (nov * (1 - k) + k);
      const gl = nol / (nol * (1 - k) + k);
      const gVis = (gv * gl * Math.max(voh, 0)) / (noh * nov);
      const fc = Math.pow(1 - Math.max(voh, 0), 5);
      a += (1 - fc) * gVis;
      b += fc * gVis;
    }
  }
  return [a / samples, b / samples];
}
