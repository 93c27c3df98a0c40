// The model-viewer example: a probe's Radiance .hdr export, as a blob URL, is
// <model-viewer>'s environment-image; the Lantern loads, is drawn with it, and the page
// shows no error. The lit render differs from model-viewer's own neutral lighting (the
// captured light reaches the model).
import { expect, test } from '@playwright/test';

test.describe.configure({ timeout: 240000 });

test('model-viewer lights the Lantern with the exported .hdr', async ({ page }) => {
  const problems: string[] = [];
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('response', (r) => {
    if (r.status() >= 400) problems.push(`${r.status()} ${r.url()}`);
  });
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console: ${m.text()}`);
  });
  await page.goto('/examples/model-viewer.html');
  await page.waitForFunction(() => document.body.dataset.ready === 'true' || document.body.dataset.error, null, { timeout: 200000 });
  expect(await page.evaluate(() => document.body.dataset.error ?? null)).toBeNull();
  const viewer = page.locator('#viewer');
  await page.waitForFunction(() => (document.getElementById('viewer') as unknown as { loaded: boolean }).loaded === true, null, { timeout: 60000 });
  expect(await viewer.evaluate((v) => (v as unknown as { environmentImage: string }).environmentImage)).toMatch(/^blob:.*#\.hdr$/);
  // Wait for model-viewer to have drawn with the captured environment, then compare with its neutral one.
  await page.waitForTimeout(3000);
  const lit = await viewer.screenshot();
  await viewer.evaluate((v) => ((v as unknown as { environmentImage: string }).environmentImage = 'neutral'));
  await page.waitForTimeout(3000);
  const neutral = await viewer.screenshot();
  expect(lit.equals(neutral), 'the captured environment changes the render').toBe(false);
  const box = await viewer.boundingBox();
  expect(box!.height).toBeGreaterThan(300); // laid out as the page's stylesheet says (420 px)
  expect(problems).toEqual([]);
});
