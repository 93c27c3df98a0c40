// SH9 on the CPU (shaders/chunks/sh9.glsl on the GPU): the basis and irradiance from
// coefficients (Ramamoorthi and Hanrahan 2001). The CPU projection and the brute-force
// irradiance are references (reference/shReference.ts).

export function sh9Basis(d: readonly number[]): number[] {
  const [x, y, z] = d as [number, number, number];
  return [0.282094791773878, 0.48860251190292 * y, 0.48860251190292 * z, 0.48860251190292 * x, 1.092548430592079 * x * y, 1.092548430592079 * y * z, 0.31539156525252 * (3 * z * z - 1), 1.092548430592079 * x * z, 0.54627421529604 * (x * x - y * y)];
}

const BAND = [Math.PI, (2 * Math.PI) / 3, (2 * Math.PI) / 3, (2 * Math.PI) / 3, Math.PI / 4, Math.PI / 4, Math.PI / 4, Math.PI / 4, Math.PI / 4];

/** coefficients: 9 x RGB. */
export function sh9Irradiance(coefficients: readonly (readonly number[])[], n: readonly number[]): [number, number, number] {
  const y = sh9Basis(n);
  const out: [number, number, number] = [0, 0, 0];
  for (let k = 0; k < 9; k++) for (let c = 0; c < 3; c++) out[c] = out[c]! + BAND[k]! * coefficients[k]![c]! * y[k]!;
  return out;
}
