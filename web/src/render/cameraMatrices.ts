// Camera matrices from a frame's pose and pinhole intrinsics (column-major, OpenGL clip
// space; the camera looks down -Z, image y down).
import type { Intrinsics, Pose } from '../common/camera';
import { quatRotate } from '../common/quat';

export type Mat4 = Float32Array;

export function multiply(a: Mat4, b: Mat4): Mat4 {
  const o = new Float32Array(16);
  for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) {
    let s = 0;
    for (let k = 0; k < 4; k++) s += a[k * 4 + r]! * b[c * 4 + k]!;
    o[c * 4 + r] = s;
  }
  return o;
}

/** Projection matching the intrinsics: pixel (u, v) = (cx + fx x/-z, cy - fy y/-z). */
export function clipFromCamera(k: Intrinsics, near = 0.02, far = 100): Mat4 {
  const m = new Float32Array(16);
  m[0] = (2 * k.fx) / k.width;
  m[5] = (2 * k.fy) / k.height;
  m[8] = 1 - (2 * k.cx) / k.width;
  m[9] = (2 * k.cy) / k.height - 1;
  m[10] = -(far + near) / (far - near);
  m[11] = -1;
  m[14] = (-2 * far * near) / (far - near);
  return m;
}

/** Inverse of worldFromCamera. */
export function cameraFromWorld(pose: Pose): Mat4 {
  const [x, y, z, w] = pose.orientation;
  const inv: [number, number, number, number] = [-x, -y, -z, w];
  const cols = [quatRotate(inv, [1, 0, 0]), quatRotate(inv, [0, 1, 0]), quatRotate(inv, [0, 0, 1])];
  const t = quatRotate(inv, pose.position);
  const m = new Float32Array(16);
  for (let c = 0; c < 3; c++) for (let r = 0; r < 3; r++) m[c * 4 + r] = cols[c]![r]!;
  m[12] = -t[0];
  m[13] = -t[1];
  m[14] = -t[2];
  m[15] = 1;
  return m;
}

/** Uniform scale s and translation p: worldFromObject. */
export function scaleTranslate(s: number, p: readonly number[]): Mat4 {
  const m = new Float32Array(16);
  m[0] = m[5] = m[10] = s;
  m[12] = p[0]!;
  m[13] = p[1]!;
  m[14] = p[2]!;
  m[15] = 1;
  return m;
}

/** Upper 3x3 inverse transpose (normals), column-major. */
export function normalMatrix(m: Mat4): Float32Array {
  const a = m[0]!, b = m[4]!, c = m[8]!, d = m[1]!, e = m[5]!, f = m[9]!, g = m[2]!, h = m[6]!, i = m[10]!;
  const A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
  const det = a * A + b * B + c * C;
  // (M^-1)^T = cofactor matrix / det; stored column by column.
  const c21 = -(b * i - c * h), c22 = a * i - c * g, c23 = -(a * h - b * g);
  const c31 = b * f - c * e, c32 = -(a * f - c * d), c33 = a * e - b * d;
  return new Float32Array([A / det, c21 / det, c31 / det, B / det, c22 / det, c32 / det, C / det, c23 / det, c33 / det]);
}
