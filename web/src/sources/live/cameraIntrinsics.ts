// Pinhole intrinsics of a WebXR camera image from its view's projection matrix, as the
// WebXR raw camera access explainer derives them: the projection maps the camera's
// frustum onto NDC, so with the image's width w and height h (pixel rows from the top)
//   fx = P[0] w / 2,  fy = P[5] h / 2,  cx = (1 - P[8]) w / 2,  cy = (1 + P[9]) h / 2
// (P column-major; P[8], P[9] are the principal point's NDC offsets, y up in NDC).
import type { Intrinsics } from '../../common/camera';

export function intrinsicsFromProjection(p: ArrayLike<number>, width: number, height: number): Intrinsics {
  return {
    fx: (p[0]! * width) / 2,
    fy: (p[5]! * height) / 2,
    cx: ((1 - p[8]!) * width) / 2,
    cy: ((1 + p[9]!) * height) / 2,
    width,
    height,
  };
}
