// SH9 irradiance on the CPU (shaders/chunks/sh9.glsl on the GPU; the basis in common/sh9.ts) from
// coefficients (Ramamoorthi and Hanrahan 2001). The CPU projection and the brute-force
// irradiance are references (reference/shReference.ts).
import { sh9Basis } from '../common/sh9';

const BAND = [Math.PI, (2 * Math.PI) / 3, (2 * Math.PI) / 3, (2 * Math.PI) / 3, Math.PI / 4, Math.PI / 4, Math.PI / 4, Math.PI / 4, Math.PI / 4];

/** coefficients: 9 x RGB. */
export function sh9Irradiance(coefficients: readonly (readonly number[])[], n: readonly number[]): [number, number, number] {
  const y = sh9Basis(n);
  const out: [number, number, number] = [0, 0, 0];
  for (let k = 0; k < 9; k++) for (let c = 0; c < 3; c++) out[c] = out[c]! + BAND[k]! * coefficients[k]![c]! * y[k]!;
  return out;
}
