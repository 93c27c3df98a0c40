// The eval's view ceiling (web/src/lab/viewCeiling.ts) against geometry known exactly: a
// square 90-degree camera sees one cube face (1/6 of the sphere), six of them facing the
// six axes see everything, and one camera's view does not grow with repeated frames.
import { describe, expect, it } from 'vitest';
import type { Intrinsics, Pose } from '../../web/src/common/camera';
import { quatFromAxisAngle } from '../../web/src/common/quat';
import { inView, viewCeiling } from '../../web/src/lab/viewCeiling';

// 90 degrees across a 64-px square image: f = 32 px. Texel centres of a 32-px face lie
// strictly inside that frustum, those of the neighbouring faces strictly outside, so the
// fraction is exact (no texel straddles the image's edge).
const SQUARE_90: Intrinsics = { fx: 32, fy: 32, cx: 32, cy: 32, width: 64, height: 64 };
const at = (axis: number[], angle: number): Pose => ({ position: [0, 0, 0], orientation: quatFromAxisAngle(axis, angle) });

describe('viewCeiling', () => {
  it('a square 90-degree view covers one cube face, 1/6 of the sphere', () => {
    expect(viewCeiling([at([0, 1, 0], 0)], SQUARE_90)).toBeCloseTo(1 / 6, 12);
  });
  it('six views along the axes cover the sphere, and repeats add nothing', () => {
    const six = [at([0, 1, 0], 0), at([0, 1, 0], Math.PI / 2), at([0, 1, 0], Math.PI), at([0, 1, 0], -Math.PI / 2), at([1, 0, 0], Math.PI / 2), at([1, 0, 0], -Math.PI / 2)];
    expect(viewCeiling(six, SQUARE_90)).toBeCloseTo(1, 12);
    expect(viewCeiling([six[0]!, six[0]!, six[2]!], SQUARE_90)).toBeCloseTo(2 / 6, 12);
  });
  it('follows the image: up in the camera is up in the image, behind is never in view', () => {
    const k: Intrinsics = { fx: 100, fy: 100, cx: 50, cy: 10, width: 100, height: 100 }; // principal point near the top row
    const q = at([0, 1, 0], 0).orientation;
    expect(inView([0, -0.5, -1], q, k)).toBe(true); // below the axis: lower in the image, still inside
    expect(inView([0, 0.5, -1], q, k)).toBe(false); // above the axis: above the image's top
    expect(inView([0, 0, 1], q, k)).toBe(false);
  });
});
