// The export run (npm run export, and its smoke in the tests): the app page replays a
// session file with the capture on and returns its lighting as files.
import type { Page } from '@playwright/test';
import { unzipSync } from 'fflate';
import type { LumicapPageApi } from '../../web/src/app/automation';

declare global {
  interface Window {
    lumicap?: LumicapPageApi;
  }
}

export type ExportWhat = 'zip' | 'hdr' | 'exr' | 'ktx2';

export interface ExportRun {
  seconds: number;
  builds: number;
  litProbes: number[];
  /** The download itself (the zip, or one format), then, for a zip, every file in it. */
  files: Array<{ name: string; bytes: Uint8Array }>;
}

/** On a page of the built app (loaded with ?autoplay=0): replays `sessionPath` and exports. */
export async function runExport(page: Page, sessionPath: string, what: ExportWhat): Promise<ExportRun> {
  const started = Date.now();
  await page.locator('#session-file').setInputFiles(sessionPath);
  await page.waitForFunction(() => document.body.dataset.playback === 'ended' || document.body.dataset.error, null, { timeout: 0 });
  const error = await page.evaluate(() => document.body.dataset.error ?? null);
  if (error) throw new Error(`the app could not replay the session: ${error}`);
  const state = await page.evaluate(() => window.lumicap!.state());
  const { name, base64 } = await page.evaluate((w) => window.lumicap!.exportLighting(w), what);
  const bytes = new Uint8Array(Buffer.from(base64, 'base64'));
  const files = [{ name, bytes }];
  if (what === 'zip') for (const [file, data] of Object.entries(unzipSync(bytes))) files.push({ name: file, bytes: data });
  return { seconds: (Date.now() - started) / 1000, builds: state.capture?.builds.length ?? 0, litProbes: state.capture?.litProbes ?? [], files };
}
