import type { MotionModelValue } from './lumicap_core';

/** The core's MotionModel enum (lumicap/alignment.h), numbered as OpenCV's MOTION_* constants. */
export const MotionModel = {
  Translation: 0,
  Euclidean: 1,
  Affine: 2,
  Homography: 3,
} as const satisfies Record<string, MotionModelValue>;
