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
  const omega = faceSolidAngles(size);
  const dirs: Array<[number, number, number]> = [];
  const colours: number[] = [];
  const weights: number[] = [];
  for (let f = 0; f < 6; f++) {
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        dirs.push(texelDirection(f, i, j, size));
        const k = (j * size + i) * 4;
        colours.push(faces[f]![k]!, faces[f]![k + 1]!, faces[f]![k + 2]!);
        weights.push(omega[j * size + i]!);
      }
    }
  }
  const out: Float32Array[] = [];
  for (let f = 0; f < 6; f++) {
    const face = new Float32Array(outSize * outSize * 4);
    for (let j = 0; j < outSize; j++) {
      for (let i = 0; i < outSize; i++) {
        const n = texelDirection(f, i, j, outSize);
        let r = 0;
        let g = 0;
        let b = 0;
        let wsum = 0;
        for (let t = 0; t < dirs.length; t++) {
          const l = dirs[t]!;
          const nol = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
          if (nol <= 0) continue;
          const hx = n[0] + l[0];
          const hy = n[1] + l[1];
          const hz = n[2] + l[2];
          const noh = (n[0] * hx + n[1] * hy + n[2] * hz) / Math.hypot(hx, hy, hz);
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
