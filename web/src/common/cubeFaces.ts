// Cube-map face geometry in the OpenGL convention (OpenGL 4.6, table 8.19), defined once
// for TypeScript and GLSL: the program loader injects this table into every shader
// (gpu/shaderConstants.ts), and shaders/chunks/cubeFace.glsl builds its functions from
// it. The C++ core has its own copy (wasm-core/src/grid/cube_faces.cpp); one test
// evaluates the three on the same directions (e2e/constants.spec.ts).
//
// Faces: 0 +X, 1 -X, 2 +Y, 3 -Y, 4 +Z, 5 -Z. A face point with coordinates s, t in
// [-1, 1] (s = sc / |ma|, t = tc / |ma|) has direction major + s * sAxis + t * tAxis; texel
// (i, j) of an N-texel face has its centre at s = (2i + 1)/N - 1, t = (2j + 1)/N - 1.
import type { Vec3 } from './vec';

export interface CubeFaceAxes {
  major: Vec3;
  sAxis: Vec3;
  tAxis: Vec3;
}

export const CUBE_FACE_COUNT = 6;

export const CUBE_FACE_AXES: readonly CubeFaceAxes[] = [
  { major: [1, 0, 0], sAxis: [0, 0, -1], tAxis: [0, -1, 0] }, // +X: (1, -t, -s)
  { major: [-1, 0, 0], sAxis: [0, 0, 1], tAxis: [0, -1, 0] }, // -X: (-1, -t, s)
  { major: [0, 1, 0], sAxis: [1, 0, 0], tAxis: [0, 0, 1] }, // +Y: (s, 1, t)
  { major: [0, -1, 0], sAxis: [1, 0, 0], tAxis: [0, 0, -1] }, // -Y: (s, -1, -t)
  { major: [0, 0, 1], sAxis: [1, 0, 0], tAxis: [0, -1, 0] }, // +Z: (s, -t, 1)
  { major: [0, 0, -1], sAxis: [-1, 0, 0], tAxis: [0, -1, 0] }, // -Z: (-s, -t, -1)
];
