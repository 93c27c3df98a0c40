// Cube-map maths on the CPU, in the OpenGL face convention (as shaders/chunks/cubeFace.glsl
// and wasm-core/src/grid/cube_faces.cpp): texel directions, exact texel solid angles,
// direction -> texel lookup. Used by the metrics, tests and references.
export type Vec3 = [number, number, number];

export function cubeFaceDirection(face: number, s: number, t: number): Vec3 {
  switch (face) {
    case 0: return [1, -t, -s];
    case 1: return [-1, -t, s];
    case 2: return [s, 1, t];
    case 3: return [s, -1, -t];
    case 4: return [s, -t, 1];
    default: return [-s, -t, -1];
  }
}

export function normalize(v: readonly number[]): Vec3 {
  const n = Math.hypot(v[0]!, v[1]!, v[2]!);
  return [v[0]! / n, v[1]! / n, v[2]! / n];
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

/** The face and texel a direction falls in (GL face selection). */
export function directionToTexel(d: readonly number[], n: number): { face: number; i: number; j: number } {
  const [x, y, z] = d as Vec3;
  const ax = Math.abs(x);
  const ay = Math.abs(y);
  const az = Math.abs(z);
  let face: number;
  let sc: number;
  let tc: number;
  let ma: number;
  if (ax >= ay && ax >= az) {
    face = x > 0 ? 0 : 1;
    ma = ax;
    sc = x > 0 ? -z : z;
    tc = -y;
  } else if (ay >= az) {
    face = y > 0 ? 2 : 3;
    ma = ay;
    sc = x;
    tc = y > 0 ? z : -z;
  } else {
    face = z > 0 ? 4 : 5;
    ma = az;
    sc = z > 0 ? x : -x;
    tc = -y;
  }
  const i = Math.min(n - 1, Math.max(0, Math.floor(((sc / ma + 1) / 2) * n)));
  const j = Math.min(n - 1, Math.max(0, Math.floor(((tc / ma + 1) / 2) * n)));
  return { face, i, j };
}
