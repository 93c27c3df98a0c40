// The mosaic shares (web/src/capture/mosaicWeights.ts) against a brute-force count over
// every pixel of the 160 x 120 registration view, with the projection written out
// independently (quatRotate per ray and per image, as projectAccumulate.frag does it).
// The shares are estimated on a 40 x 30 grid of rays: one ray per 16 pixels, so a share
// is resolved to about 1/40 along an image edge crossing the view: tolerance 0.03.
import { describe, expect, it } from 'vitest';
import { type MosaicImage, mosaicWeights } from '../../web/src/capture/mosaicWeights';
import { quatConjugate, quatFromAxisAngle, quatMultiply, quatRotate } from '../../web/src/common/quat';
import type { Quat } from '../../web/src/common/vec';

const DEG = Math.PI / 180;
const VIEW = { fx: 140, fy: 140, cx: 80, cy: 60, width: 160, height: 120 };
const KEPT = { fx: 280, fy: 280, cx: 160, cy: 120, width: 320, height: 240 };

const yawPitch = (yawDeg: number, pitchDeg: number): Quat => quatMultiply(quatFromAxisAngle([0, 1, 0], yawDeg * DEG), quatFromAxisAngle([1, 0, 0], pitchDeg * DEG));

const image = (q: Quat, exposureSeconds = 0.01): MosaicImage => ({ orientation: q, intrinsics: KEPT, exposureSeconds, falloffFraction: 0.1, imageWeight: 1 });

/** Every pixel centre of the view: each image's weight t^2 x falloff x far-field, shared per pixel. */
function bruteForce(view: Quat, images: MosaicImage[]): { shares: number[]; uncovered: number } {
  const shares = images.map(() => 0);
  let hits = 0;
  for (let y = 0; y < VIEW.height; y++) {
    for (let x = 0; x < VIEW.width; x++) {
      const d = quatRotate(view, [(x + 0.5 - VIEW.cx) / VIEW.fx, -(y + 0.5 - VIEW.cy) / VIEW.fy, -1]);
      const w = images.map((img) => {
        const c = quatRotate(quatConjugate(img.orientation), d);
        if (c[2] >= -1e-6) return 0;
        const k = img.intrinsics;
        const u = k.cx + (k.fx * c[0]) / -c[2];
        const v = k.cy - (k.fy * c[1]) / -c[2];
        if (u < 0 || v < 0 || u >= k.width || v >= k.height) return 0;
        const falloff = Math.min(1, Math.min(u, v, k.width - u, k.height - v) / (img.falloffFraction * Math.min(k.width, k.height)));
        return img.exposureSeconds ** 2 * falloff * img.imageWeight;
      });
      const total = w.reduce((s, v) => s + v, 0);
      if (total <= 0) continue;
      hits++;
      w.forEach((v, i) => (shares[i]! += v / total));
    }
  }
  return { shares: shares.map((s) => (hits > 0 ? s / hits : 0)), uncovered: 1 - hits / (VIEW.width * VIEW.height) };
}

describe('mosaic shares', () => {
  const cases: Array<{ name: string; view: Quat; images: MosaicImage[] }> = [
    { name: 'one image straight ahead', view: yawPitch(0, 0), images: [image(yawPitch(0, 0))] },
    { name: 'two images left and right, overlapping in the middle', view: yawPitch(0, 0), images: [image(yawPitch(20, 0)), image(yawPitch(-20, 0))] },
    { name: 'a longer exposure dominates the overlap (t^2)', view: yawPitch(5, 10), images: [image(yawPitch(15, 0), 0.02), image(yawPitch(-10, 5), 0.01), image(yawPitch(0, 40))] },
    { name: 'half the view outside every image', view: yawPitch(60, 0), images: [image(yawPitch(20, 0)), image(yawPitch(0, -30))] },
    { name: 'looking up, images rolled about the view', view: yawPitch(30, 70), images: [image(yawPitch(0, 60)), image(yawPitch(90, 65)), image(yawPitch(180, 75))] },
  ];
  for (const c of cases) {
    it(`${c.name}: within 0.03 of a per-pixel count`, () => {
      const fast = mosaicWeights({ orientation: c.view, intrinsics: VIEW }, c.images);
      const slow = bruteForce(c.view, c.images);
      expect(fast.uncovered).toBeCloseTo(slow.uncovered, 1);
      expect(Math.abs(fast.uncovered - slow.uncovered)).toBeLessThan(0.03);
      c.images.forEach((_, i) => expect(Math.abs(fast.shares[i]! - slow.shares[i]!), `image ${i}`).toBeLessThan(0.03));
      const sum = fast.shares.reduce((s, v) => s + v, 0);
      expect(sum).toBeCloseTo(slow.uncovered < 1 ? 1 : 0, 9);
    });
  }

  it('the covered mask marks exactly the rays some image reaches (a view half outside)', () => {
    const m = mosaicWeights({ orientation: yawPitch(60, 0), intrinsics: VIEW }, [image(yawPitch(20, 0))]);
    const covered = m.covered.reduce((s, v) => s + v, 0);
    expect(covered / m.covered.length).toBeCloseTo(1 - m.uncovered, 12);
    expect(m.uncovered).toBeGreaterThan(0.2);
    expect(m.uncovered).toBeLessThan(0.8);
  });
});
