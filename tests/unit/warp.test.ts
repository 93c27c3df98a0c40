import { describe, expect, it } from 'vitest';
import { SplitMix64 } from '../../web/src/common/rng';
import { IDENTITY3, applyWarp, invert3, maxCornerDistance } from '../../web/src/core/warp';

function multiply(a: readonly number[], b: readonly number[]): number[] {
  const out = new Array<number>(9).fill(0);
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) for (let k = 0; k < 3; k++) out[r * 3 + c]! += a[r * 3 + k]! * b[k * 3 + c]!;
  return out;
}

describe('warp maths', () => {
  it('invert3 gives the inverse of random well-conditioned matrices (checked by multiplication)', () => {
    const rng = new SplitMix64(3);
    for (let n = 0; n < 50; n++) {
      const m = IDENTITY3.map((v) => v + rng.uniform(-0.3, 0.3));
      const p = multiply(m, invert3(m));
      p.forEach((v, i) => expect(v).toBeCloseTo(IDENTITY3[i]!, 12));
    }
  });

  it('applyWarp divides by the homogeneous coordinate', () => {
    expect(applyWarp([2, 0, 0, 0, 2, 0, 0, 0, 2], 3, 4)).toEqual([3, 4]);
    expect(applyWarp([1, 0, 0, 0, 1, 0, 0.5, 0, 1], 2, 4)).toEqual([1, 2]);
  });

  it('maxCornerDistance of a pure shift is the shift length', () => {
    expect(maxCornerDistance(IDENTITY3, [1, 0, 0.3, 0, 1, 0.4, 0, 0, 1], 10, 10)).toBeCloseTo(0.5, 14);
  });

  it('invert3 rejects a singular matrix', () => {
    expect(() => invert3([1, 2, 3, 2, 4, 6, 0, 0, 1])).toThrow('warp is singular');
  });

  it('SplitMix64 is deterministic and matches the reference sequence for seed 0', () => {
    // First output of SplitMix64 seeded with 0 (Vigna's reference implementation).
    expect(new SplitMix64(0).next()).toBe(0xe220a8397b1dcdafn);
  });
});
