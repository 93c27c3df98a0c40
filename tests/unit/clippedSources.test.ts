// Which clipped-source estimate a probe keeps across builds (capture/clippedSources.ts
// carryClippedSources): a new estimate replaces the kept one; without one, the kept
// estimate survives only where no image of the new build looked. Checked texel by texel
// against the rule written out directly.
import { describe, expect, it } from 'vitest';
import { type ClippedSourcesOfBuild, carryClippedSources, clipFlags } from '../../web/src/capture/clippedSources';

const N = 4; // face size
const TEXELS = 6 * N * N;

function build(seenTexels: number[], patchTexels: number[] | null): ClippedSourcesOfBuild {
  const seen = new Uint8Array(TEXELS);
  for (const k of seenTexels) seen[k] = 1;
  const patch = patchTexels ? { texels: Uint32Array.from(patchTexels), rgb: Float32Array.from(patchTexels.flatMap((k) => [k, k + 0.25, k + 0.5])) } : null;
  return { flags: new Uint8Array(TEXELS), clippedTexels: 0, seen, sources: [], patch };
}

describe('carryClippedSources', () => {
  it('a new estimate replaces the kept one, whatever it covers', () => {
    const kept = build([1, 2, 3], [1, 2, 3]);
    const now = build([5], [5]);
    const r = carryClippedSources(kept, now);
    expect(r.record).toBe(now);
    expect(r.reapply).toBeNull();
  });

  it('a refill (no image saw anything) writes the whole kept estimate again', () => {
    const kept = build([1, 2, 3, 4], [1, 2, 3]);
    const r = carryClippedSources(kept, build([], null));
    expect(Array.from(r.reapply!.texels)).toEqual([1, 2, 3]);
    expect(Array.from(r.reapply!.rgb)).toEqual(Array.from(kept.patch!.rgb));
    expect(r.record.patch).toBe(r.reapply);
  });

  it('where the new build saw a texel and made no estimate, its judgement stands', () => {
    // Texels 10..19 were estimated; the new build saw 10..14 (unclipped, or a region the
    // estimator now refuses): only 15..19 keep the estimate.
    const patched = Array.from({ length: 10 }, (_, q) => 10 + q);
    const kept = build(patched, patched);
    const r = carryClippedSources(kept, build([10, 11, 12, 13, 14, 40], null));
    expect(Array.from(r.reapply!.texels)).toEqual([15, 16, 17, 18, 19]);
    const rgb = Array.from(r.reapply!.rgb);
    [15, 16, 17, 18, 19].forEach((k, q) => expect(rgb.slice(q * 3, q * 3 + 3)).toEqual([k, k + 0.25, k + 0.5]));
  });

  it('a rebuild that saw every estimated texel drops the estimate', () => {
    const kept = build([7, 8], [7, 8]);
    const now = build([7, 8, 9], null);
    const r = carryClippedSources(kept, now);
    expect(r.reapply).toBeNull();
    expect(r.record).toBe(now);
  });

  it('nothing kept: the new build is the record', () => {
    const now = build([1], null);
    expect(carryClippedSources(null, now)).toEqual({ record: now, reapply: null });
  });
});

describe('clipFlags', () => {
  it('marks seen texels (any image) and clipped channels (no unclipped count)', () => {
    const faces = Array.from({ length: 6 }, () => new Float32Array(N * N * 4));
    faces[2]!.set([0, 3, 3, 3], 0); // seen by 3 images, red clipped in all
    faces[2]!.set([1, 1, 1, 1], 4); // seen, nothing clipped
    faces[5]!.set([0, 0, 0, 2], (N * N - 1) * 4); // seen, all clipped
    const r = clipFlags(faces, N);
    expect(r.clippedTexels).toBe(2);
    expect(r.flags[2 * N * N]).toBe(1);
    expect(r.flags[6 * N * N - 1]).toBe(7);
    expect(Array.from(r.seen).reduce((a, b) => a + b, 0)).toBe(3);
    expect(r.seen[2 * N * N + 1]).toBe(1);
  });
});
