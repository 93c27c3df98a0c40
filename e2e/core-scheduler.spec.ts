// The browser build of the wasm core runs the capture scheduler (the per-frame path
// through shared Float64Arrays) the same as the Node build the unit tests use.
import { expect, test } from '@playwright/test';
import { openLab } from './helpers/lab';

test('the browser wasm core classifies frames into cones and schedules a build', async ({ page }) => {
  await openLab(page);
  const result = await page.evaluate(() => {
    const core = window.lumicapLab!.core;
    const config = { ...core.defaultSchedulerConfig(), firstBuildReadyCones: 1 };
    const s = new core.CaptureScheduler(config);
    const at = Object.fromEntries(core.frameLayout().input.map((n, i) => [n, i])) as Record<string, number>;
    const out = core.frameLayout().output;
    const fx = 320 / Math.tan((32 * Math.PI) / 180);
    const decisions: Record<string, number>[] = [];
    for (let i = 0; i < 3; i++) {
      const input = s.inputView();
      input.fill(0);
      input[at['timestampSeconds']!] = i;
      input[at['imageId']!] = i + 1;
      input[at['py']!] = 1.5;
      input[at['qw']!] = 1; // identity: looking down -Z, the -Z face centre (cone 49)
      input[at['fx']!] = fx;
      input[at['fy']!] = fx;
      input[at['cx']!] = 320;
      input[at['cy']!] = 240;
      input[at['width']!] = 640;
      input[at['height']!] = 480;
      s.onFrame();
      const o = s.outputView();
      decisions.push(Object.fromEntries(out.map((n, k) => [n, o[k]!])));
    }
    const pending = s.pendingBuilds();
    s.delete();
    return { decisions, pending };
  });
  expect(result.decisions.map((d) => d['cone'])).toEqual([49, 49, 49]);
  expect(result.decisions.map((d) => d['keep'])).toEqual([1, 1, 1]);
  expect(result.decisions[2]!['buildNeeded']).toBe(1);
  expect(result.pending).toEqual([0]);
});
