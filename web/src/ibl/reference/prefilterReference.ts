// Brute-force GGX prefiltering on the CPU, the slow obviously-correct reference for the
// GPU prefilter (shaders/passes/ggxPrefilter.frag): with n = v = r, for every output
// direction n, a weighted sum over every source texel l,
//   P(n) = sum_l L(l) D(n.h) (n.l) dOmega / sum_l D(n.h) (n.l) dOmega,  h = (n + l) / |n + l|
// which is what GGX importance sampling with n.l weights estimates (its pdf over l is
// D(h) / 4 when n = v, a constant factor).
import { faceSolidAngles, texelDirection } from '../../common/cubeMath';

function ggxD(noh: number, alpha: number): number {
  const a2 = alpha * alpha;
  const d = noh * noh * (a2 - 1) + 1;
  return a2 / (Math.PI * d * d);
}

export function prefilterReference(faces: Float32Array[], size: number, outSize: number, alpha: number): Float32Array[] {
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
  const out: Float32Array[] = [];
  for (let f = 0; f < 6; f++) {
    const face = new Float32Array(outSize * outSize * 4);
    for (let j = 0; j < outSize; j++) {
      for (let i = 0; i < outSize; i++) {
        const [nx, ny, nz] = texelDirection(f, i, j, outSize);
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
          // n.h with h = (n + l) / |n + l|: n.(n + l) = 1 + n.l and |n + l|^2 = 2 + 2 n.l.
          const noh = (1 + nol) / Math.sqrt(2 + 2 * nol);
          const w = ggxD(noh, alpha) * nol * weights[t]!;
          r += colours[3 * t]! * w;
          g += colours[3 * t + 1]! * w;
          b += colours[3 * t + 2]! * w;
          wsum += w;
        }
        face.set([r / wsum, g / wsum, b / wsum, 1], (j * outSize + i) * 4);
      }
    }
    out.push(face);
  }
  return out;
}
