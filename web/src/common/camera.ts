// The camera model every layer shares: a pinhole camera with a pose. The camera looks
// down its -Z, +Y up in the image; image y grows downwards from the top-left corner.
import type { Quat, Vec3 } from './vec';

export interface Pose {
  /** worldFromCamera translation, metres. */
  position: Vec3;
  /** worldFromCamera rotation, unit quaternion (x, y, z, w). */
  orientation: Quat;
}

/** Pinhole intrinsics in pixels of the delivered image (y down, origin at the top-left corner). */
export interface Intrinsics {
  fx: number;
  fy: number;
  cx: number;
  cy: number;
  width: number;
  height: number;
}
