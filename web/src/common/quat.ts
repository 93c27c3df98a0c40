// Unit quaternions (x, y, z, w), Hamilton product, acting on column vectors:
// rotate(q, v) = q v q*. Matches glm::dquat with (w, x, y, z) reordered.
import type { Quat, Vec3 } from './vec';

export const IDENTITY_QUAT: Quat = [0, 0, 0, 1];

export function quatMultiply(p: readonly number[], q: readonly number[]): Quat {
  const [px, py, pz, pw] = p as Quat;
  const [qx, qy, qz, qw] = q as Quat;
  return [pw * qx + px * qw + py * qz - pz * qy, pw * qy - px * qz + py * qw + pz * qx, pw * qz + px * qy - py * qx + pz * qw, pw * qw - px * qx - py * qy - pz * qz];
}

export function quatFromAxisAngle(axis: readonly number[], angle: number): Quat {
  const [x, y, z] = axis as Vec3;
  const n = Math.hypot(x, y, z);
  const s = Math.sin(angle / 2) / n;
  return [x * s, y * s, z * s, Math.cos(angle / 2)];
}

export function quatConjugate(q: readonly number[]): Quat {
  return [-q[0]!, -q[1]!, -q[2]!, q[3]!];
}

export function quatNormalize(q: readonly number[]): Quat {
  const n = Math.hypot(q[0]!, q[1]!, q[2]!, q[3]!);
  return [q[0]! / n, q[1]! / n, q[2]! / n, q[3]! / n];
}

export function quatRotate(q: readonly number[], v: readonly number[]): Vec3 {
  const [x, y, z, w] = q as Quat;
  const [vx, vy, vz] = v as Vec3;
  // t = 2 (q.xyz x v); v' = v + w t + q.xyz x t
  const tx = 2 * (y * vz - z * vy);
  const ty = 2 * (z * vx - x * vz);
  const tz = 2 * (x * vy - y * vx);
  return [vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx)];
}

export function quatSlerp(a: readonly number[], b: readonly number[], t: number): Quat {
  let [bx, by, bz, bw] = b as Quat;
  let cos = a[0]! * bx + a[1]! * by + a[2]! * bz + a[3]! * bw;
  if (cos < 0) (bx = -bx), (by = -by), (bz = -bz), (bw = -bw), (cos = -cos);
  if (cos > 0.9995) return quatNormalize([a[0]! + t * (bx - a[0]!), a[1]! + t * (by - a[1]!), a[2]! + t * (bz - a[2]!), a[3]! + t * (bw - a[3]!)]);
  const theta = Math.acos(cos);
  const sa = Math.sin((1 - t) * theta) / Math.sin(theta);
  const sb = Math.sin(t * theta) / Math.sin(theta);
  return [sa * a[0]! + sb * bx, sa * a[1]! + sb * by, sa * a[2]! + sb * bz, sa * a[3]! + sb * bw];
}

/** Camera orientation from yaw (about +Y), pitch (about the camera's X), roll (about its view axis). */
export function quatFromYawPitchRoll(yaw: number, pitch: number, roll: number): Quat {
  return quatMultiply(quatMultiply(quatFromAxisAngle([0, 1, 0], yaw), quatFromAxisAngle([1, 0, 0], pitch)), quatFromAxisAngle([0, 0, 1], roll));
}
