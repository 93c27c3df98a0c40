// 3x3 warps in pixel coordinates (row-major), as OpenCV and the core use them.
export type Mat3 = readonly number[];

export const IDENTITY3: Mat3 = [1, 0, 0, 0, 1, 0, 0, 0, 1];

export function applyWarp(w: Mat3, x: number, y: number): [number, number] {
  const u = w[0]! * x + w[1]! * y + w[2]!;
  const v = w[3]! * x + w[4]! * y + w[5]!;
  const s = w[6]! * x + w[7]! * y + w[8]!;
  return [u / s, v / s];
}

export function invert3(m: Mat3): number[] {
  const [a, b, c, d, e, f, g, h, i] = m as [number, number, number, number, number, number, number, number, number];
  const A = e * i - f * h;
  const B = -(d * i - f * g);
  const C = d * h - e * g;
  const det = a * A + b * B + c * C;
  if (!Number.isFinite(det) || Math.abs(det) < 1e-300) throw new Error('warp is singular');
  return [
    A / det, -(b * i - c * h) / det, (b * f - c * e) / det,
    B / det, (a * i - c * g) / det, -(a * f - c * d) / det,
    C / det, -(a * h - b * g) / det, (a * e - b * d) / det,
  ];
}

/** Largest distance in pixels between where two warps send the image's four corners. */
export function maxCornerDistance(a: Mat3, b: Mat3, width: number, height: number): number {
  let worst = 0;
  for (const x of [0, width - 1]) {
    for (const y of [0, height - 1]) {
      const [ax, ay] = applyWarp(a, x, y);
      const [bx, by] = applyWarp(b, x, y);
      worst = Math.max(worst, Math.hypot(ax - bx, ay - by));
    }
  }
  return worst;
}
