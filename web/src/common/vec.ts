// Small vector types shared by every layer (plain tuples: cheap to copy into uniforms
// and typed arrays). Conventions (WebXR local-floor): metres, right-handed, Y up.
export type Vec3 = [number, number, number];
/** Unit quaternion (x, y, z, w), Hamilton product (see quat.ts). */
export type Quat = [number, number, number, number];

export function normalize(v: readonly number[]): Vec3 {
  const n = Math.hypot(v[0]!, v[1]!, v[2]!);
  return [v[0]! / n, v[1]! / n, v[2]! / n];
}

export function dot(a: readonly number[], b: readonly number[]): number {
  return a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
}
