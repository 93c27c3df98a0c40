// The app shell in headless Chromium on SwiftShader: WebGL2 with the float extensions
// the capture needs, the wasm core loaded, and OpenCV's ECC run through embind.
import { expect, test } from '@playwright/test';

test.beforeEach(async ({ page }) => {
  page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
  await page.goto('/');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
});

test('WebGL2 offers float render targets, float blending and float filtering', async ({ page }) => {
  const gpu = await page.evaluate(() => window.lumicap!.gpu);
  expect(gpu.webgl2).toBe(true);
  expect(gpu.extensions['EXT_color_buffer_float']).toBe(true);
  expect(gpu.extensions['EXT_float_blend']).toBe(true);
  expect(gpu.extensions['OES_texture_float_linear']).toBe(true);
  expect(gpu.missing).toEqual([]);
});

test('the page shows the core build info: OpenCV version and wasm size', async ({ page }) => {
  await expect(page.locator('#message')).toBeHidden();
  await expect(page.locator('#build-info dd[data-key="OpenCV"]')).toHaveText(/^4\.6\.0/);
  await expect(page.locator('#build-info dd[data-key="target"]')).toHaveText('wasm32 (release)');
  const size = await page.locator('#build-info dd[data-key="wasm size"]').textContent();
  // The real module is about 1 MB; a missing or placeholder file would be tiny.
  const rawMb = Number(/^([\d.]+) MB raw/.exec(size ?? '')?.[1]);
  expect(rawMb).toBeGreaterThan(0.3);
  expect(rawMb).toBeLessThan(5);
});

test('embind ECC (OpenCV findTransformECC, homography) recovers a known sub-pixel warp within 0.05 px', async ({ page }) => {
  // Run it again here (not only the start-up copy) with a second texture seed.
  const result = await page.evaluate(() => ({ startup: window.lumicap!.selfCheck, again: window.lumicap!.runSelfCheck(128, 21) }));
  for (const r of [result.startup, result.again]) {
    expect(r.ok, r.error).toBe(true);
    // 0.05 px is the acceptance bound; analytic images leave only the aligner's own
    // error (0.017 px natively on the same pair).
    expect(r.cornerErrorPx).toBeLessThan(0.05);
    expect(r.correlation).toBeGreaterThan(0.999);
  }
  await expect(page.locator('#self-check dd[data-key="ECC homography"]')).toHaveClass('good');
});
