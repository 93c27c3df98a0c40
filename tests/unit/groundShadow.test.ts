// The ground shadow's hemisphere cells (common/groundShadow.ts): unit directions above the
// floor, of equal solid angle, that integrate the floor's cosine-weighted irradiance.
import { describe, expect, it } from 'vitest';
import { GROUND_SHADOW_DIRECTIONS, groundShadowDirections } from '../../web/src/common/groundShadow';

describe('ground shadow cells', () => {
  const cells = groundShadowDirections();
  it('are unit directions above the floor, one per cell', () => {
    expect(cells).toHaveLength(GROUND_SHADOW_DIRECTIONS);
    for (const d of cells) {
      expect(Math.abs(Math.hypot(...d) - 1)).toBeLessThan(1e-12);
      expect(d[1]).toBeGreaterThan(0);
    }
  });
  it('have equal solid angle: their heights are the midpoints of K equal bands of cos(theta)', () => {
    const ys = cells.map((d) => d[1]).sort((a, b) => a - b);
    ys.forEach((y, k) => expect(Math.abs(y - (k + 0.5) / GROUND_SHADOW_DIRECTIONS)).toBeLessThan(1e-12));
  });
  it('integrate a uniform sky on the floor to pi (E = integral of L cos over the hemisphere) and spread evenly in azimuth', () => {
    const e = cells.reduce((s, d) => s + d[1] * ((2 * Math.PI) / GROUND_SHADOW_DIRECTIONS), 0);
    expect(Math.abs(e - Math.PI)).toBeLessThan(1e-12);
    // A sky brighter to one side (L = 1 + x) gives the floor the same irradiance (the x term
    // integrates to zero): the golden-angle spiral's imbalance is a few per cent.
    const tilt = cells.reduce((s, d) => s + d[0] * d[1] * ((2 * Math.PI) / GROUND_SHADOW_DIRECTIONS), 0);
    expect(Math.abs(tilt) / Math.PI).toBeLessThan(0.05);
  });
});
