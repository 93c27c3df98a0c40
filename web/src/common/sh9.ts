// SH9 basis on the CPU (shaders/chunks/sh9.glsl on the GPU; the order WebXR light
// estimation and three.js use: 1, y, z, x, xy, yz, 3z^2 - 1, xz, x^2 - y^2), and the
// rotation of SH9 radiance from one frame into another, and the projection of a cube map.
import { faceSolidAngles, texelDirection } from './cubeMath';

export function sh9Basis(d: readonly number[]): number[] {
  const [x, y, z] = d as [number, number, number];
  return [0.282094791773878, 0.48860251190292 * y, 0.48860251190292 * z, 0.48860251190292 * x, 1.092548430592079 * x * y, 1.092548430592079 * y * z, 0.31539156525252 * (3 * z * z - 1), 1.092548430592079 * x * z, 0.54627421529604 * (x * x - y * y)];
}

/**
 * A cube map (six RGBA float faces, GL order) projected onto SH9 over every texel with its
 * exact solid angle: c_k = sum L Y_k dOmega, 9 x RGB (three.js's SphericalHarmonics3 and
 * WebXR's sphericalHarmonicsCoefficients hold these). The export's sidecar, and the
 * reference the GPU's projection is tested against (ibl/reference/shReference.ts).
 */
export function projectSh9(faces: readonly Float32Array[], size: number): number[][] {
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

/** 64 directions spread over the sphere (a Fibonacci lattice): more than enough to fit 9 coefficients exactly. */
const FIT_DIRECTIONS: number[][] = Array.from({ length: 64 }, (_, k) => {
  const y = 1 - (2 * k + 1) / 64;
  const r = Math.sqrt(1 - y * y);
  const phi = k * Math.PI * (3 - Math.sqrt(5));
  return [r * Math.cos(phi), y, r * Math.sin(phi)];
});

/** Solves the 9 x 9 system m x = b in place (Gaussian elimination, partial pivoting). */
function solve9(m: number[][], b: number[][]): number[][] {
  for (let c = 0; c < 9; c++) {
    let p = c;
    for (let r = c + 1; r < 9; r++) if (Math.abs(m[r]![c]!) > Math.abs(m[p]![c]!)) p = r;
    [m[c], m[p]] = [m[p]!, m[c]!];
    [b[c], b[p]] = [b[p]!, b[c]!];
    for (let r = c + 1; r < 9; r++) {
      const f = m[r]![c]! / m[c]![c]!;
      for (let k = c; k < 9; k++) m[r]![k]! -= f * m[c]![k]!;
      for (let ch = 0; ch < 3; ch++) b[r]![ch]! -= f * b[c]![ch]!;
    }
  }
  const x = Array.from({ length: 9 }, () => [0, 0, 0]);
  for (let r = 8; r >= 0; r--) {
    for (let ch = 0; ch < 3; ch++) {
      let s = b[r]![ch]!;
      for (let k = r + 1; k < 9; k++) s -= m[r]![k]! * x[k]![ch]!;
      x[r]![ch] = s / m[r]![r]!;
    }
  }
  return x;
}

/**
 * SH9 radiance given in frame P (27 floats, coefficient-major RGB) as seen in frame C:
 * L_C(d) = L_P(R d), R = `pFromC` (3 x 3, column-major). Each band is closed under
 * rotation, so a least-squares fit of L_P(R d) at 64 directions gives the rotated
 * coefficients exactly (up to rounding).
 */
export function rotateSh9(sh: ArrayLike<number>, pFromC: ArrayLike<number>): Float32Array {
  const m = Array.from({ length: 9 }, () => new Array<number>(9).fill(0));
  const b = Array.from({ length: 9 }, () => [0, 0, 0]);
  for (const d of FIT_DIRECTIONS) {
    const rd = [0, 1, 2].map((r) => pFromC[r]! * d[0]! + pFromC[3 + r]! * d[1]! + pFromC[6 + r]! * d[2]!);
    const yc = sh9Basis(d);
    const yp = sh9Basis(rd);
    for (let ch = 0; ch < 3; ch++) {
      let v = 0;
      for (let k = 0; k < 9; k++) v += sh[k * 3 + ch]! * yp[k]!;
      for (let k = 0; k < 9; k++) b[k]![ch]! += yc[k]! * v;
    }
    for (let r = 0; r < 9; r++) for (let k = 0; k < 9; k++) m[r]![k]! += yc[r]! * yc[k]!;
  }
  const x = solve9(m, b);
  return Float32Array.from(x.flat());
}
