// SH9 on the CPU (shaders/chunks/sh9.glsl on the GPU): basis, projection of a cube map,
// irradiance. Ramamoorthi and Hanrahan 2001.
import { faceSolidAngles, texelDirection } from './cubeMath';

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

/** Projects a cube map (six float RGBA faces) onto SH9: 9 x RGB coefficients. */
export function projectSh9(faces: Float32Array[], size: number): number[][] {
  const omega = faceSolidAngles(size);
  const out = Array.from({ length: 9 }, () => [0, 0, 0]);
  for (let f = 0; f < 6; f++) {
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        const y = sh9Basis(texelDirection(f, i, j, size));
        const w = omega[j * size + i]!;
        const k = (j * size + i) * 4;
        for (let b = 0; b < 9; b++) for (let c = 0; c < 3; c++) out[b]![c] = out[b]![c]! + faces[f]![k + c]! * y[b]! * w;
      }
    }
  }
  return out;
}
