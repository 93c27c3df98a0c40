// Page-side helpers for GPU capture tests: read back cube faces as base64 floats, and
// decode them in Node.
import type { Page } from '@playwright/test';

export function decodeFaces(b64: string[]): Float32Array[] {
  return b64.map((s) => {
    const bytes = Buffer.from(s, 'base64');
    return new Float32Array(bytes.buffer, bytes.byteOffset, bytes.byteLength / 4);
  });
}

/** Waits for the app to finish playing the current source. */
export async function playToEnd(page: Page, query: string): Promise<void> {
  await page.goto(`/?${query}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.waitForFunction(() => document.body.dataset.playback === 'ended' || !!document.body.dataset.error, null, { timeout: 240000 });
  const error = await page.evaluate(() => document.body.dataset.error ?? '');
  if (error) throw new Error(`page error: ${error}`);
}
