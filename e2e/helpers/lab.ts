// The lab page (web/lab.html): a WebGL2 canvas, the wasm core and lumicap's building
// blocks on window.lumicapLab, for tests that drive passes and captures on data they
// control. App behaviour is tested on the app page through window.lumicap instead.
import type { Page } from '@playwright/test';

export async function openLab(page: Page): Promise<void> {
  await page.goto('/lab.html');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const error = await page.evaluate(() => document.body.dataset.error ?? '');
  if (error) throw new Error(`the lab did not start: ${error}`);
}
