// A one-minute run of `npm run soak` (the same driver), so it cannot rot. Correctness
// only: the run captures, builds and evicts, the sampler's figures are real, the
// budget's accounting stays near its budget; no growth threshold (the soak measures).
import { expect, test } from '@playwright/test';
import { SMOKE_SOAK, installGlObjectCounter, runSoak, soakLines } from '../tools/soak/runSoak';

test('soak smoke: a minute of capture under a small budget, sampled', async ({ page }) => {
  test.setTimeout(240000);
  await installGlObjectCounter(page);
  await page.goto(`/?autoplay=0&model=lantern&budget=${SMOKE_SOAK.budgetMb}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const r = await runSoak(page, SMOKE_SOAK, () => {});
  for (const line of soakLines(r)) console.log(line);
  expect(r.pageErrors).toEqual([]);
  expect(r.samples.length).toBeGreaterThanOrEqual(5);
  const last = r.samples.at(-1)!;
  expect(last.framesShown).toBeGreaterThan(50);
  expect(last.builds).toBeGreaterThan(0);
  expect(last.evictedImages, 'an 8 MB budget is exceeded within the minute').toBeGreaterThan(0);
  for (const s of r.samples) {
    expect(s.jsHeapBytes).toBeGreaterThan(1e6);
    expect(s.wasmHeapBytes).toBeGreaterThanOrEqual(32 * 2 ** 20); // INITIAL_MEMORY
    expect(s.glObjectsTotal).toBeGreaterThan(10); // the counter sees the app's objects
    // Enforced after each build: over by at most the images of the probe in use.
    expect(s.gpuImageBytes + s.gpuMapBytes).toBeLessThan(2 * SMOKE_SOAK.budgetMb * 2 ** 20);
  }
  expect(r.growth.map((g) => g.metric)).toEqual(['JS heap (bytes, after GC)', 'wasm heap (bytes)', 'GPU bytes, images + maps (budget accounting)', 'live WebGL objects']);
  for (const g of r.growth) expect(Number.isFinite(g.growth) && Number.isFinite(g.peakGrowth), g.metric).toBe(true);
});
