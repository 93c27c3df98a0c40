// The cube as the GPU reads it, on the CPU: bilinear between texel centres and seamless
// across face edges (GL_TEXTURE_CUBE_MAP_SEAMLESS, always on in WebGL2; OpenGL 4.6,
// 8.13.1: a tap outside the face is taken from the texel of the adjacent face it falls
// in). For the references: the continuous radiance a shading read of the mirror sees.
import { CUBE_FACE_AXES } from '../../common/cubeFaces';
import { cubeFaceDirection, directionFace, directionToTexel } from '../../common/cubeMath';
import { normalize } from '../../common/vec';

/** Offset of texel (i, j) of `face` in a face's RGBA array, redirected to the adjacent face when outside [0, n). */
function tap(face: number, i: number, j: number, n: number): { face: number; at: number } {
  if (i >= 0 && i < n && j >= 0 && j < n) return { face, at: (j * n + i) * 4 };
  const t = directionToTexel(normalize(cubeFaceDirection(face, (2 * i + 1) / n - 1, (2 * j + 1) / n - 1)), n);
  return { face: t.face, at: (t.j * n + t.i) * 4 };
}

/** Bilinear RGB of a cube (six N x N float RGBA faces) at a unit direction, seamless, into out[0..2]. */
export function sampleCubeSeamless(faces: readonly Float32Array[], n: number, d: readonly number[], out: Float64Array): void {
  const face = directionFace(d);
  const { major, sAxis, tAxis } = CUBE_FACE_AXES[face]!;
  const ma = d[0]! * major[0] + d[1]! * major[1] + d[2]! * major[2];
  const s = (d[0]! * sAxis[0] + d[1]! * sAxis[1] + d[2]! * sAxis[2]) / ma;
  const t = (d[0]! * tAxis[0] + d[1]! * tAxis[1] + d[2]! * tAxis[2]) / ma;
  const x = ((s + 1) / 2) * n - 0.5; // texel centres at integers
  const y = ((t + 1) / 2) * n - 0.5;
  const x0 = Math.floor(x);
  const y0 = Math.floor(y);
  const fx = x - x0;
  const fy = y - y0;
  out[0] = out[1] = out[2] = 0;
  for (let dj = 0; dj < 2; dj++) {
    for (let di = 0; di < 2; di++) {
      const w = (di ? fx : 1 - fx) * (dj ? fy : 1 - fy);
      if (w === 0) continue;
      const p = tap(face, x0 + di, y0 + dj, n);
      const f = faces[p.face]!;
      out[0] += w * f[p.at]!;
      out[1] += w * f[p.at + 1]!;
      out[2] += w * f[p.at + 2]!;
    }
  }
}
