// The bundled demo shows the product (tools/make-demo-session.ts): an AR user's 40 s walk
// around the object placed 1 m ahead of the first frame, looking at it, glancing up and
// around now and then, looped by the app. Counted from the object's own mask
// (automation's debug.recordObjectCoverage: the object drawn flat into a target of its
// own and read back, per shown frame): in how many of the demo's frames the object is in
// view and how much of the view it covers. The loop starts again at frame 0 without
// feeding anything to the capture twice. Printed: the final map's coverage as the app
// reports it (the capture panel's 'seen' and 'ready cones', and the map's own alpha).
import { type Page, expect, test } from '@playwright/test';
import { decodeFaces } from './helpers/cubeReadback';

interface Sample {
  index: number;
  timestampSeconds: number;
  fraction: number;
}

/** Plays the default page's demo once with the object's coverage recorded; returns one sample per frame of the first pass. */
async function firstPass(page: Page, query: string): Promise<{ samples: Sample[]; frameCount: number }> {
  await page.goto(`/?speed=max&autoplay=0${query}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const source = await page.evaluate(() => {
    const l = window.lumicap!;
    l.debug.recordObjectCoverage(true);
    l.player.play();
    return l.state().source!;
  });
  expect(source.loop, 'the bundled demo loops').toBe(true);
  await expect(page.locator('#loop')).toBeChecked();
  await page.waitForFunction(() => (window.lumicap!.state().source?.loops ?? 0) >= 1 || !!document.body.dataset.error, null, { timeout: 420000, polling: 250 });
  await expect(page.locator('#message')).toBeHidden();
  const log = (await page.evaluate(() => window.lumicap!.debug.objectCoverage()))!;
  // The paused open showed frame 0 once before play (its delivery may land after recording began).
  const start = Math.max(0, log.findIndex((s) => s.index === 1) - 1);
  const samples = log.slice(start, start + source.frameCount);
  // One sample per frame of the first pass, in order.
  expect(samples.map((s) => s.index)).toEqual(Array.from({ length: source.frameCount }, (_, i) => i));
  return { samples, frameCount: source.frameCount };
}

function summary(samples: Sample[]) {
  const f = samples.map((s) => s.fraction).sort((a, b) => a - b);
  const share = (pred: (x: number) => boolean) => f.filter(pred).length / f.length;
  const pct = (x: number) => `${(100 * x).toFixed(2)}%`;
  return {
    inView: share((x) => x > 0),
    atLeast02: share((x) => x >= 0.002),
    atLeast1: share((x) => x >= 0.01),
    text: `object in view in ${pct(share((x) => x > 0))} of ${f.length} frames; >= 0.2% of the view in ${pct(share((x) => x >= 0.002))}, >= 1% in ${pct(share((x) => x >= 0.01))}; coverage p20 ${pct(f[Math.floor(0.2 * f.length)]!)}, median ${pct(f[f.length >> 1]!)}, max ${pct(f[f.length - 1]!)}`,
  };
}

/** Solid-angle share of a cube map's texels with alpha (the map's coverage) >= 0.5, its mean alpha, and how many texels hold a NaN. */
function mapCoverage(faces: Float32Array[]): { covered: number; meanAlpha: number; nanTexels: number } {
  const n = Math.round(Math.sqrt(faces[0]!.length / 4));
  let total = 0;
  let covered = 0;
  let alpha = 0;
  let nanTexels = 0;
  for (const face of faces) {
    for (let y = 0; y < n; y++) {
      for (let x = 0; x < n; x++) {
        const u = (2 * (x + 0.5)) / n - 1;
        const v = (2 * (y + 0.5)) / n - 1;
        const w = (1 + u * u + v * v) ** -1.5;
        const k = (y * n + x) * 4;
        const a = face[k + 3]!;
        if ([0, 1, 2, 3].some((c) => Number.isNaN(face[k + c]!))) nanTexels++;
        total += w;
        alpha += w * Math.min(Math.max(a, 0), 1);
        if (a >= 0.5) covered += w;
      }
    }
  }
  return { covered: covered / total, meanAlpha: alpha / total, nanTexels };
}

test('the bundled demo keeps the placed Lantern in view, loops, and captures each frame once', async ({ page }) => {
  test.setTimeout(600000);
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const t0 = Date.now();
  const { samples, frameCount } = await firstPass(page, '');
  const passSeconds = (Date.now() - t0) / 1000;
  const s = summary(samples);
  console.log(`demo (Lantern, ${frameCount} frames, first pass ${passSeconds.toFixed(0)} s at max speed): ${s.text}`);
  // The Lantern is a thin pole and lamp 0.35 m tall: from eye height at 0.5-3 m its
  // silhouette is 0.2-0.7% of the 64-degree view (1% needs a bulkier object: the Duck below).
  expect(s.inView).toBeGreaterThanOrEqual(0.8);
  expect(s.atLeast02).toBeGreaterThanOrEqual(0.8);

  // The loop: frame 0 again, with its own timestamps; nothing is captured twice.
  const atWrap = await page.evaluate(() => window.lumicap!.state());
  await page.waitForFunction((n) => window.lumicap!.state().framesShown >= n + 20, atWrap.framesShown, { timeout: 60000 });
  // The split view is one click away while the demo plays: the same object under the
  // ground truth beside the captured-light one, from the next frame.
  await page.locator('#split-view').check();
  await expect(page.locator('#lighting-info')).toHaveText(/; right: ground truth \(st_fagans_interior_1k\.hdr\)$/);
  await page.evaluate(() => window.lumicap!.player.pause());
  const later = await page.evaluate(() => window.lumicap!.state());
  expect(await page.evaluate(() => document.body.dataset.playback)).toBe('looped');
  expect(later.source!.loops).toBe(1);
  expect(later.capture!.keptImages).toBe(atWrap.capture!.keptImages);
  expect(later.capture!.builds).toEqual(atWrap.capture!.builds);
  const log = (await page.evaluate(() => window.lumicap!.debug.objectCoverage()))!;
  const again = log.slice(log.findIndex((x) => x.index === frameCount - 1) + 1);
  expect(again.length).toBeGreaterThanOrEqual(20);
  expect(again.map((x) => x.index).slice(0, 20)).toEqual(Array.from({ length: 20 }, (_, i) => i));
  await expect(page.locator('#message')).toBeHidden();

  // The final map's coverage, as the app reports it now.
  const probes = later.capture!.litProbes;
  expect(probes.length).toBeGreaterThan(0);
  const panel = await page.locator('#capture-info').evaluate((dl) => Object.fromEntries([...dl.querySelectorAll('dd')].map((dd) => [(dd as HTMLElement).dataset.key, dd.textContent])));
  const maps: string[] = [];
  for (const p of probes) {
    const m = mapCoverage(decodeFaces((await page.evaluate((probe) => window.lumicap!.probeMap(probe), p))!));
    maps.push(`probe ${p}: map alpha >= 0.5 over ${(100 * m.covered).toFixed(1)}% of the sphere (solid angle), mean alpha ${m.meanAlpha.toFixed(2)}, ${m.nanTexels} texels holding NaN`);
  }
  console.log(
    `demo capture after one pass: ${later.capture!.probeCount} probe(s), lit ${probes.join(', ')}, ${later.capture!.keptImages} kept images, ${later.capture!.builds.length} builds; ` +
      `capture panel (last captured frame's probe ${panel['probe']}): seen ${panel['seen']}, ready cones ${panel['ready cones']}; ${maps.join('; ')}; object lit by: ${later.lighting}`,
  );
  expect(errors).toEqual([]);
});

test('the demo with a compact object: the Duck covers at least 1% of the view in at least 80% of the frames', async ({ page }) => {
  test.setTimeout(600000);
  // Capture off: only the frames and the object (same trajectory, same placement).
  const { samples, frameCount } = await firstPass(page, '&model=duck&capture=off');
  const s = summary(samples);
  console.log(`demo (Duck, ${frameCount} frames): ${s.text}`);
  expect(s.atLeast1).toBeGreaterThanOrEqual(0.8);
});
