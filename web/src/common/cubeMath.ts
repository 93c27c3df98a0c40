// Cube-map maths on the CPU, from the face table of cubeFaces.ts (the same table the
// shaders get): texel directions, exact texel solid angles, direction -> texel lookup.
// Used by the metrics, tests and references.
import { CUBE_FACE_AXES } from './cubeFaces';
import { type Vec3, dot, normalize } from './vec';

export function cubeFaceDirection(face: number, s: number, t: number): Vec3 {
  const { major, sAxis, tAxis } = CUBE_FACE_AXES[face] ?? CUBE_FACE_AXES[5]!;
  return [major[0] + s * sAxis[0] + t * tAxis[0], major[1] + s * sAxis[1] + t * tAxis[1], major[2] + s * sAxis[2] + t * tAxis[2]];
}

/** Unit direction through the centre of texel (i, j) of an N-texel face. */
export function texelDirection(face: number, i: number, j: number, n: number): Vec3 {
  return normalize(cubeFaceDirection(face, (2 * i + 1) / n - 1, (2 * j + 1) / n - 1));
}

const cornerArea = (x: number, y: number) => Math.atan2(x * y, Math.sqrt(x * x + y * y + 1));

/** Exact solid angle of texel (i, j) of an N-texel face, steradians. */
export function texelSolidAngle(i: number, j: number, n: number): number {
  const s0 = (2 * i) / n - 1;
  const t0 = (2 * j) / n - 1;
  const s1 = s0 + 2 / n;
  const t1 = t0 + 2 / n;
  return cornerArea(s1, t1) - cornerArea(s0, t1) - cornerArea(s1, t0) + cornerArea(s0, t0);
}

/** Solid angles of every texel of one face (the same for all six), row-major. */
export function faceSolidAngles(n: number): Float64Array {
  const out = new Float64Array(n * n);
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) out[j * n + i] = texelSolidAngle(i, j, n);
  return out;
}

/** The face a direction falls in: GL face selection (the largest |component|; x before y before z on ties). */
export function directionFace(d: readonly number[]): number {
  const ax = Math.abs(d[0]!);
  const ay = Math.abs(d[1]!);
  const az = Math.abs(d[2]!);
  if (ax >= ay && ax >= az) return d[0]! > 0 ? 0 : 1;
  if (ay >= az) return d[1]! > 0 ? 2 : 3;
  return d[2]! > 0 ? 4 : 5;
}

/** The face and texel a direction falls in. */
export function directionToTexel(d: readonly number[], n: number): { face: number; i: number; j: number } {
  const face = directionFace(d);
  const { major, sAxis, tAxis } = CUBE_FACE_AXES[face]!;
  const ma = dot(d, major);
  const i = Math.min(n - 1, Math.max(0, Math.floor(((dot(d, sAxis) / ma + 1) / 2) * n)));
  const j = Math.min(n - 1, Math.max(0, Math.floor(((dot(d, tAxis) / ma + 1) / 2) * n)));
  return { face, i, j };
}
