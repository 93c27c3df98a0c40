// Replay in headless Chromium: the bundled demo session by URL, file picker and drag-
// and-drop, played to the end; the frame count and last pose shown match the
// manifest. The malformed corpus shows each session's specific message and leaves
// the app usable.
import fs from 'node:fs';
import path from 'node:path';
import { type Page, expect, test } from '@playwright/test';
import { installCrashingWorker } from './helpers/crashingWorker';
import { SessionReader } from '../web/src/sources/sessionReader';

const DEMO = 'data/sessions/demo.zip';
const corpus = path.resolve(import.meta.dirname, '..', 'tests', 'fixtures', 'malformed');

async function demoBytes(page: Page): Promise<Buffer> {
  const r = await page.request.get(`/${DEMO}`);
  expect(r.ok(), 'the demo session is served (npm run setup makes it)').toBe(true);
  return r.body();
}

async function expectPlayedToTheEnd(page: Page, bytes: Buffer): Promise<void> {
  const manifest = SessionReader.fromBytes(new Uint8Array(bytes)).manifest;
  await page.waitForFunction(() => document.body.dataset.playback === 'ended', null, { timeout: 90000 });
  const info = page.locator('#frame-info');
  const n = manifest.frames.length;
  await expect(info.locator('dd[data-key="frame"]')).toHaveText(`${n} / ${n}`);
  expect(await info.getAttribute('data-index')).toBe(String(n - 1));
  const last = manifest.frames[n - 1]!;
  expect(JSON.parse((await info.getAttribute('data-pose'))!)).toEqual({ position: last.position, orientation: last.orientation });
  await expect(page.locator('#source-label')).toContainText(`${n} frames`);
  await expect(page.locator('#message')).toBeHidden();
}

test('the demo session loads by URL and plays to the end', async ({ page }) => {
  await page.goto(`/?session=${DEMO}&speed=max`);
  await expectPlayedToTheEnd(page, await demoBytes(page));
});

test('a session opened with the file picker plays to the end', async ({ page }) => {
  await page.goto('/?speed=max&autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const bytes = await demoBytes(page);
  await page.locator('#session-file').setInputFiles({ name: 'demo.zip', mimeType: 'application/zip', buffer: bytes });
  await expectPlayedToTheEnd(page, bytes);
});

test('a session dropped on the page plays to the end', async ({ page }) => {
  await page.goto('/?speed=max&autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const bytes = await demoBytes(page);
  const transfer = await page.evaluateHandle(async (url) => {
    const blob = await (await fetch(url)).blob();
    const dt = new DataTransfer();
    dt.items.add(new File([blob], 'demo.zip', { type: 'application/zip' }));
    return dt;
  }, `/${DEMO}`);
  await page.dispatchEvent('#view', 'dragover', { dataTransfer: transfer });
  await expect(page.locator('#drop-hint')).toBeVisible();
  await page.dispatchEvent('#view', 'drop', { dataTransfer: transfer });
  await expect(page.locator('#drop-hint')).toBeHidden();
  await expectPlayedToTheEnd(page, bytes);
});

test('every malformed session shows its specific message and the app stays usable', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto('/?speed=max&autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const expected = JSON.parse(fs.readFileSync(path.join(corpus, 'expected.json'), 'utf8')) as Array<{ file: string; message: string }>;
  for (const c of expected) {
    await page.locator('#session-file').setInputFiles(path.join(corpus, c.file));
    await expect(page.locator('#message')).toHaveText(new RegExp(`^${c.message.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}`));
  }
  // A body-corrupt JPEG passes the checks up front and fails when its frame is decoded.
  await page.locator('#session-file').setInputFiles(path.join(corpus, 'jpeg-body-corrupt.zip'));
  await expect(page.locator('#message')).toHaveText(/^frame 1 image 'frames\/000001.jpg' could not be decoded/);
  // Images larger than the GPU's texture limit: refused when opened, with both sizes.
  await page.locator('#session-file').setInputFiles(path.join(corpus, 'images-beyond-gpu-limit.zip'));
  await expect(page.locator('#message')).toHaveText(/^the session's images are up to 12000 pixels wide or high; this GPU's textures hold at most \d+/);
  // A ground truth whose panorama is not on the server: the session plays, the missing split view is explained.
  await page.locator('#session-file').setInputFiles(path.join(corpus, 'ground-truth-not-fetched.zip'));
  // (vite preview answers a missing file with the index page: HTTP 200, not a .hdr)
  await expect(page.locator('#message')).toHaveText(/^No split view: the ground-truth panorama data\/hdri\/not_fetched_1k.hdr (could not be fetched \(HTTP 404\)|is missing or not a readable Radiance .hdr image)/);
  // Still usable: a good session plays.
  await page.locator('#session-file').setInputFiles(path.join(corpus, 'valid.zip'));
  await page.waitForFunction(() => document.body.dataset.playback === 'ended');
  await expect(page.locator('#frame-info dd[data-key="frame"]')).toHaveText('3 / 3');
  await expect(page.locator('#message')).toBeHidden();
  expect(errors).toEqual([]);
});

test('sessions are read in a worker, a new one per session, ended when done', async ({ page }) => {
  // Counted in the page (a worker that lives a few milliseconds can end before the
  // test runner attaches to it): every Worker made, by name, and every terminate().
  await page.addInitScript(() => {
    const Original = window.Worker;
    const w = window as unknown as { __workers: { made: string[]; ended: number } };
    w.__workers = { made: [], ended: 0 };
    window.Worker = class extends Original {
      constructor(url: string | URL, options?: WorkerOptions) {
        super(url, options);
        w.__workers.made.push(options?.name ?? String(url));
      }
      override terminate(): void {
        w.__workers.ended++;
        super.terminate();
      }
    } as typeof Worker;
  });
  const counts = () => page.evaluate(() => (window as unknown as { __workers: { made: string[]; ended: number } }).__workers);
  await page.goto('/?speed=max&autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const readers = (made: string[]) => made.filter((n) => n === 'lumicap session reader').length;
  expect(readers((await counts()).made)).toBe(1); // the page's own session (the demo)
  for (const f of ['valid.zip', 'valid.zip']) {
    // The previous session's 'ended' stays until the new source is shown: clear it, or the
    // wait below can return before the second file's worker exists (it did, once, in CI).
    await page.evaluate(() => delete document.body.dataset.playback);
    await page.locator('#session-file').setInputFiles(path.join(corpus, f));
    await page.waitForFunction(() => document.body.dataset.playback === 'ended');
  }
  const c = await counts();
  expect(readers(c.made)).toBe(3);
  // Each worker ends when its file is read (the glTF parser's too, which may still be at work).
  await expect.poll(async () => { const n = await counts(); return n.ended - n.made.length; }, { timeout: 60000 }).toBe(0);
});

test('a session worker that crashes: a message, the app keeps running, and the next session gets a new worker', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await installCrashingWorker(page, 'sessionParse');
  await page.goto('/?speed=max&autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.evaluate(() => ((window as unknown as { __crashNextWorker: boolean }).__crashNextWorker = true));
  await page.locator('#session-file').setInputFiles(path.join(corpus, 'valid.zip'));
  await expect(page.locator('#message')).toHaveText(/^the session could not be read: its worker failed \(.*simulated crash/);
  await page.locator('#session-file').setInputFiles(path.join(corpus, 'valid.zip'));
  await page.waitForFunction(() => document.body.dataset.playback === 'ended');
  await expect(page.locator('#frame-info dd[data-key="frame"]')).toHaveText('3 / 3');
  await expect(page.locator('#message')).toBeHidden();
  expect(errors).toEqual([]);
});
