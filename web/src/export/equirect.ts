// Cube map -> equirectangular panorama, in three.js's convention (what scene.environment,
// HDRLoader / EXRLoader users and model-viewer's environment-image read), so a file
// exported here lights a three.js scene the way the probe lights lumicap's:
//   u = atan2(d.z, d.x) / 2pi + 1/2,   v = asin(d.y) / pi + 1/2   (v = 1: straight up)
// (three.js src/renderers/shaders/ShaderChunk/common.glsl.js, equirectUv). The panorama's
// row 0 is the top (v = 1), as in a Radiance file; pixel centres at ((i + 1/2) / W, ...).
// The cube is read bilinearly between texel centres (OpenGL face table, cubeFaces.ts),
// clamped at a face's edge (half a texel from the seam).
import { CUBE_FACE_AXES } from '../common/cubeFaces';
import { directionFace } from '../common/cubeMath';
import type { Vec3 } from '../common/vec';

/** Unit direction through pixel centre (i, j) of a W x H panorama, row 0 at the top. */
export function equirectPixelDirection(i: number, j: number, width: number, height: number): Vec3 {
  const phi = ((i + 0.5) / width - 0.5) * 2 * Math.PI; // atan2(z, x)
  const theta = (0.5 - (j + 0.5) / height) * Math.PI; // asin(y): row 0 looks up
  const c = Math.cos(theta);
  return [c * Math.cos(phi), Math.sin(theta), c * Math.sin(phi)];
}

/** Bilinear RGBA of a cube (six N x N float RGBA faces, row 0 = face row 0) at a unit direction. */
export function sampleCube(faces: readonly Float32Array[], n: number, d: Vec3, out: Float32Array, at = 0): void {
  const face = directionFace(d);
  const { major, sAxis, tAxis } = CUBE_FACE_AXES[face]!;
  const ma = d[0] * major[0] + d[1] * major[1] + d[2] * major[2];
  const s = (d[0] * sAxis[0] + d[1] * sAxis[1] + d[2] * sAxis[2]) / ma;
  const t = (d[0] * tAxis[0] + d[1] * tAxis[1] + d[2] * tAxis[2]) / ma;
  // Continuous texel coordinates with centres at integers.
  const x = Math.min(Math.max(((s + 1) / 2) * n - 0.5, 0), n - 1);
  const y = Math.min(Math.max(((t + 1) / 2) * n - 0.5, 0), n - 1);
  const x0 = Math.min(Math.floor(x), n - 2);
  const y0 = Math.min(Math.floor(y), n - 2);
  const fx = x - x0;
  const fy = y - y0;
  const f = faces[face]!;
  const a = (y0 * n + x0) * 4;
  const b = a + 4;
  const c = a + n * 4;
  const e = c + 4;
  for (let k = 0; k < 4; k++) {
    out[at + k] = (f[a + k]! * (1 - fx) + f[b + k]! * fx) * (1 - fy) + (f[c + k]! * (1 - fx) + f[e + k]! * fx) * fy;
  }
}

/** The panorama of a cube: RGBA float, row 0 at the top; 4N x 2N matches the cube's texel size at the equator. */
export function cubeToEquirect(faces: readonly Float32Array[], n: number, width = 4 * n, height = 2 * n): Float32Array {
  if (faces.length !== 6 || faces.some((f) => f.length !== n * n * 4)) throw new Error(`a cube needs six ${n} x ${n} RGBA faces`);
  const out = new Float32Array(width * height * 4);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) sampleCube(faces, n, equirectPixelDirection(i, j, width, height), out, (j * width + i) * 4);
  }
  return out;
}

/** The same pixels with row order reversed (three.js data textures and EXR files keep row 0 at the bottom). */
export function flipRows(rgba: Float32Array, width: number, height: number): Float32Array {
  const out = new Float32Array(rgba.length);
  const row = width * 4;
  for (let j = 0; j < height; j++) out.set(rgba.subarray(j * row, (j + 1) * row), (height - 1 - j) * row);
  return out;
}
