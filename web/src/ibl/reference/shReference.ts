// CPU references for the SH9 and irradiance passes: the exact projection of a cube map
// onto SH9 and brute-force hemisphere integration of irradiance, over every texel.
import { faceSolidAngles, texelDirection } from '../../common/cubeMath';

/** Brute-force irradiance E(n) = sum over texels L max(n.w, 0) dOmega: the reference. */
export function bruteForceIrradiance(faces: Float32Array[], size: number, n: readonly number[]): [number, number, number] {
  const omega = faceSolidAngles(size);
  const out: [number, number, number] = [0, 0, 0];
  for (let f = 0; f < 6; f++) {
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        const d = texelDirection(f, i, j, size);
        const c = n[0]! * d[0] + n[1]! * d[1] + n[2]! * d[2];
        if (c <= 0) continue;
        const w = c * omega[j * size + i]!;
        const k = (j * size + i) * 4;
        out[0] += faces[f]![k]! * w;
        out[1] += faces[f]![k + 1]! * w;
        out[2] += faces[f]![k + 2]! * w;
      }
    }
  }
  return out;
}

/** Projects a cube map (six float RGBA faces) onto SH9: 9 x RGB coefficients (common/sh9.ts: the export uses it too). */
export { projectSh9 } from '../../common/sh9';
