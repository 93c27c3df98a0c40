// Live AR helpers that need no browser: camera intrinsics from a WebXR projection matrix.
import { describe, expect, it } from 'vitest';
import { intrinsicsFromProjection } from '../../web/src/sources/live/cameraIntrinsics';

// An asymmetric OpenGL frustum, as a phone's camera view has (principal point off centre).
function frustum(l: number, r: number, b: number, t: number, n: number, f: number): number[] {
  return [(2 * n) / (r - l), 0, 0, 0, 0, (2 * n) / (t - b), 0, 0, (r + l) / (r - l), (t + b) / (t - b), -(f + n) / (f - n), -1, 0, 0, (-2 * f * n) / (f - n), 0];
}

describe('intrinsicsFromProjection', () => {
  it('gives the pinhole that maps camera points to the same pixels as the projection matrix', () => {
    const w = 640;
    const h = 480;
    for (const [l, r, b, t] of [[-0.05, 0.05, -0.0375, 0.0375], [-0.061, 0.043, -0.029, 0.041], [-0.02, 0.07, -0.05, 0.01]] as const) {
      const p = frustum(l, r, b, t, 0.1, 100);
      const k = intrinsicsFromProjection(p, w, h);
      for (const [x, y, z] of [[0.3, -0.2, -2], [-1, 0.5, -3], [0.01, 0.02, -0.5]] as const) {
        // The reference: clip = P [x y z 1], NDC, then pixels with rows from the top.
        const cx = p[0]! * x + p[8]! * z;
        const cy = p[5]! * y + p[9]! * z;
        const cw = -z;
        const px = ((cx / cw + 1) / 2) * w;
        const py = ((1 - cy / cw) / 2) * h;
        // The pinhole: u = fx X / depth + cx, v = cy - fy Y / depth (camera y up, rows down).
        expect(k.fx * (x / -z) + k.cx).toBeCloseTo(px, 9);
        expect(k.cy - k.fy * (y / -z)).toBeCloseTo(py, 9);
      }
    }
  });
  it('keeps the image size', () => {
    const k = intrinsicsFromProjection(frustum(-1, 1, -1, 1, 1, 10), 320, 240);
    expect([k.width, k.height, k.fx, k.cx, k.cy]).toEqual([320, 240, 160, 160, 120]);
  });
});
