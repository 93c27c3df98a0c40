// The compact sources' lobe normalisation (web/src/common/compactSources.ts): the closed
// form of W(alpha) = integral over l of D(h) (n.l) with n = v, against a brute-force
// integration over the hemisphere of l, and its limits.
import { describe, expect, it } from 'vitest';
import { LOBE_NORMALISATION_TABLE, lobeNormalisation } from '../../web/src/common/compactSources';

function ggxD(noh: number, alpha: number): number {
  const a2 = alpha * alpha;
  const d = noh * noh * (a2 - 1) + 1;
  return a2 / (Math.PI * d * d);
}

/** W by the midpoint rule over the angle of l from n (h halfway), fine enough for the narrowest lobe. */
function bruteForceW(alpha: number): number {
  const n = 2_000_000;
  let sum = 0;
  const dt = Math.PI / 2 / n;
  for (let i = 0; i < n; i++) {
    const theta = (i + 0.5) * dt;
    sum += ggxD(Math.cos(theta / 2), alpha) * Math.cos(theta) * 2 * Math.PI * Math.sin(theta) * dt;
  }
  return sum;
}

describe('lobeNormalisation', () => {
  // Tolerance 1e-4 relative: the midpoint rule resolves the r = 0.1 lobe (0.02 rad wide)
  // with 25000 steps; it is the brute force's error, not the closed form's.
  for (const r of [0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 0.99, 1]) {
    it(`matches brute-force integration at r = ${r}`, () => {
      const alpha = r * r;
      expect(Math.abs(lobeNormalisation(alpha) / bruteForceW(alpha) - 1)).toBeLessThan(1e-4);
    });
  }
  it('is 4 for a mirror and 1 at roughness 1 (D = 1/pi), and the table holds it', () => {
    expect(lobeNormalisation(0)).toBeCloseTo(4, 9);
    expect(lobeNormalisation(1)).toBe(1);
    expect(LOBE_NORMALISATION_TABLE[0]).toBeCloseTo(4, 9);
    expect(LOBE_NORMALISATION_TABLE[LOBE_NORMALISATION_TABLE.length - 1]).toBe(1);
    expect(LOBE_NORMALISATION_TABLE[32]).toBeCloseTo(lobeNormalisation(0.25), 12);
  });
});
