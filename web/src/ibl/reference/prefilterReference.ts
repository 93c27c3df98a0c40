// Brute-force GGX prefiltering on the CPU, the slow obviously-correct reference for the
// GPU prefilter (shaders/passes/ggxPrefilter.frag): with n = v = r, for every output
// direction n, a weighted sum over every source texel l,
//   P(n) = sum_l L(l) D(n.h) (n.l) dOmega / sum_l D(n.h) (n.l) dOmega,  h = (n + l) / |n + l|
// which is what GGX importance sampling with n.l weights estimates (its pdf over l is
// D(h) / 4 when n = v, a constant factor).
//
// A sum over texel centres is a fair quadrature only while the lobe spans several texels.
// At roughness 0.05 the lobe is 0.3 degrees wide, under half a 128-px texel, and the
// centre sum then depends on where the lobe falls on the grid (a one-texel sun: 2.5-18%).
// So where the lobe is narrower than two texels, the texels within max(20 alpha, 2.5
// texels) of n are split into S x S parts (S = ceil(2 texel / alpha), at most 32, parts'
// solid angles exact) valued by the cube's seamless bilinear read, the radiance a mirror
// read of this cube sees (cubeBilinear.ts). Wider lobes keep the centre sum: S = 1 there.
import { faceSolidAngles, texelDirection, texelSolidAngle } from '../../common/cubeMath';
import { type Vec3, normalize } from '../../common/vec';
import { sampleCubeSeamless } from './cubeBilinear';
import { CUBE_FACE_AXES } from '../../common/cubeFaces';

function ggxD(noh: number, alpha: number): number {
  const a2 = alpha * alpha;
  const d = noh * noh * (a2 - 1) + 1;
  return a2 / (Math.PI * d * d);
}

/** The reference on the texel centres of an outSize-texel cube: six RGBA faces. */
export function prefilterReference(faces: Float32Array[], size: number, outSize: number, alpha: number): Float32Array[] {
  const directions: Vec3[] = [];
  for (let f = 0; f < 6; f++) for (let j = 0; j < outSize; j++) for (let i = 0; i < outSize; i++) directions.push(texelDirection(f, i, j, outSize));
  const all = prefilterAt(faces, size, directions, alpha);
  return Array.from({ length: 6 }, (_, f) => all.slice(f * outSize * outSize * 4, (f + 1) * outSize * outSize * 4));
}

/** The reference at unit directions n (n = v = r): RGBA per direction. */
export function prefilterAt(faces: readonly Float32Array[], size: number, directions: readonly Vec3[], alpha: number): Float32Array {
  // Flattened source: direction, colour and solid angle of every texel (typed arrays: the
  // bench runs this over 256-px cubes at 1536 directions per roughness).
  const omega = faceSolidAngles(size);
  const count = 6 * size * size;
  const dirs = new Float64Array(3 * count);
  const colours = new Float64Array(3 * count);
  const weights = new Float64Array(count);
  let t = 0;
  for (let f = 0; f < 6; f++) {
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++, t++) {
        dirs.set(texelDirection(f, i, j, size), 3 * t);
        const k = (j * size + i) * 4;
        colours[3 * t] = faces[f]![k]!;
        colours[3 * t + 1] = faces[f]![k + 1]!;
        colours[3 * t + 2] = faces[f]![k + 2]!;
        weights[t] = omega[j * size + i]!;
      }
    }
  }
  const texelAngle = 2 / size; // rad, a texel's width at a face's centre
  const parts = Math.min(32, Math.max(1, Math.ceil((2 * texelAngle) / Math.max(alpha, 1e-6))));
  const cosNear = parts > 1 ? Math.cos(Math.max(20 * alpha, 2.5 * texelAngle)) : 2; // 2: nothing is near
  const value = new Float64Array(3);
  const out = new Float32Array(directions.length * 4);
  for (let o = 0; o < directions.length; o++) {
    const [nx, ny, nz] = directions[o]!;
    let r = 0;
    let g = 0;
    let b = 0;
    let wsum = 0;
    for (let t = 0; t < count; t++) {
      const lx = dirs[3 * t]!;
      const ly = dirs[3 * t + 1]!;
      const lz = dirs[3 * t + 2]!;
      const nol = nx * lx + ny * ly + nz * lz;
      if (nol <= 0) continue;
      if (nol > cosNear) {
        // Split the texel: parts of the (size * parts)-texel grid, bilinear values.
        const tf = Math.floor(t / (size * size));
        const ti = t % size;
        const tj = Math.floor(t / size) % size;
        const { major, sAxis, tAxis } = CUBE_FACE_AXES[tf]!;
        for (let b2 = 0; b2 < parts; b2++) {
          for (let a2 = 0; a2 < parts; a2++) {
            const si = ti * parts + a2;
            const sj = tj * parts + b2;
            const fs = (2 * si + 1) / (size * parts) - 1;
            const ft = (2 * sj + 1) / (size * parts) - 1;
            const d = normalize([major[0] + fs * sAxis[0] + ft * tAxis[0], major[1] + fs * sAxis[1] + ft * tAxis[1], major[2] + fs * sAxis[2] + ft * tAxis[2]]);
            const dnl = nx * d[0] + ny * d[1] + nz * d[2];
            if (dnl <= 0) continue;
            sampleCubeSeamless(faces, size, d, value);
            const w = ggxD((1 + dnl) / Math.sqrt(2 + 2 * dnl), alpha) * dnl * texelSolidAngle(si, sj, size * parts);
            r += value[0]! * w;
            g += value[1]! * w;
            b += value[2]! * w;
            wsum += w;
          }
        }
        continue;
      }
      // n.h with h = (n + l) / |n + l|: n.(n + l) = 1 + n.l and |n + l|^2 = 2 + 2 n.l.
      const noh = (1 + nol) / Math.sqrt(2 + 2 * nol);
      const w = ggxD(noh, alpha) * nol * weights[t]!;
      r += colours[3 * t]! * w;
      g += colours[3 * t + 1]! * w;
      b += colours[3 * t + 2]! * w;
      wsum += w;
    }
    out.set([r / wsum, g / wsum, b / wsum, 1], o * 4);
  }
  return out;
}
