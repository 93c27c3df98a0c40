// The guidance hint against the core's 54 cones with known empty ones.
import { describe, expect, it } from 'vitest';
import { coverageHint, hintText } from '../../web/src/ui/coverageHint';
import { loadNodeCore } from './nodeCore';

describe('coverage hint', () => {
  it('points at the largest empty region, not a lone empty cone', async () => {
    const core = (await loadNodeCore()).module;
    const dirs = core.coneDirections();
    const dir = (k: number) => [dirs[3 * k]!, dirs[3 * k + 1]!, dirs[3 * k + 2]!];
    // Seen: everything but the cones above 40 degrees elevation, and one lone cone on the horizon behind.
    const behind = [...Array(54).keys()].reduce((b, k) => (dir(k)[2]! > dir(b)[2]! ? k : b), 0);
    const images = [...Array(54).keys()].map((k) => (dir(k)[1]! > Math.sin((40 * Math.PI) / 180) || k === behind ? 0 : 3));
    const upper = images.filter((n) => n === 0).length - 1;
    expect(upper).toBeGreaterThan(3);
    const h = coverageHint(images, dirs, [0, 0, -1])!;
    expect(h.text).toBe('look up');
    expect(h.direction[1]).toBeGreaterThan(0.9);
    expect(h.share).toBeGreaterThan(3 / 54);
  });
  it('says nothing when every cone has an image', async () => {
    const core = (await loadNodeCore()).module;
    expect(coverageHint(Array(54).fill(1), core.coneDirections(), [0, 0, -1])).toBeNull();
  });
  it('turns the right way', () => {
    expect(hintText([-1, 0, 0], [0, 0, -1])).toBe('turn left'); // -X is to the left of -Z
    expect(hintText([1, 0, 0], [0, 0, -1])).toBe('turn right');
    expect(hintText([0, 0, 1], [0, 0, -1])).toBe('turn around');
    expect(hintText([0, -0.9, -0.3], [0, 0, -1])).toBe('look down');
    expect(hintText([0.05, 0.5, -0.85], [0, 0, -1])).toBe('look ahead and up');
  });
});
