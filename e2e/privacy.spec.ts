// Camera data stays on the device (issue #19): every request the app makes while it
// replays a session, renders a synthetic one and runs live AR (emulated) goes to the
// page's own origin; links that name another origin are refused with a message, and
// nothing is fetched from there.
import { type Page, type Request, expect, test } from '@playwright/test';
import { xrTestRuntimeScript } from './helpers/bundleXrRuntime';

/** Every request of the page's context, and those that leave its origin. */
function recordRequests(page: Page): { all: string[]; offOrigin: () => string[] } {
  const all: string[] = [];
  const origin = new URL(test.info().project.use.baseURL!).origin;
  page.context().on('request', (r: Request) => all.push(r.url()));
  const local = (u: string) => u.startsWith('data:') || u.startsWith('blob:') || new URL(u).origin === origin;
  return { all, offOrigin: () => all.filter((u) => !local(u)) };
}

test('replay, synthetic and live AR make no request off the page origin', async ({ page }) => {
  test.setTimeout(300000);
  const requests = recordRequests(page);
  // Replay: the bundled demo, played to the end at full speed.
  await page.goto('/?speed=max');
  await page.waitForFunction(() => document.body.dataset.playback === 'ended', null, { timeout: 120000 });
  // Synthetic: a short rendered session.
  await page.goto('/?synthetic=lebombo_1k.hdr&duration=2&width=160&height=120&face=32&speed=max');
  await page.waitForFunction(() => document.body.dataset.playback === 'ended', null, { timeout: 120000 });
  // Live AR under IWER with the test camera: a few seconds of look-around, recording on.
  await page.addInitScript({ content: await xrTestRuntimeScript() });
  await page.goto('/?autoplay=0&face=32');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.waitForFunction(() => (window as unknown as { __xrTest: { ready: boolean } }).__xrTest.ready);
  await page.check('#ar-record-start');
  await page.click('#enter-ar');
  await page.waitForFunction(() => document.body.dataset.ar === 'running' || document.body.dataset.ar === 'failed', null, { timeout: 60000 });
  expect(await page.evaluate(() => document.body.dataset.ar)).toBe('running');
  await page.evaluate(() => (window as unknown as { __xrTest: { startLookAround(): void } }).__xrTest.startLookAround());
  await page.waitForFunction(() => (window.lumicap!.live()?.kept ?? 0) >= 3, null, { timeout: 120000, polling: 500 });
  await page.click('#ar-record');
  await expect(page.locator('#ar-download')).toBeVisible({ timeout: 60000 });
  console.log(`privacy: ${requests.all.length} requests, ${requests.offOrigin().length} off the origin`);
  expect(requests.all.length).toBeGreaterThan(10); // the recorder saw the app's own fetches
  expect(requests.offOrigin()).toEqual([]);
});

for (const [param, value, message] of [
  ['session', 'https://example.invalid/session.zip', "session=https://example.invalid/session.zip is not on this page's origin"],
  ['session', '//192.168.1.1/s.zip', "session=http://192.168.1.1/s.zip is not on this page's origin"],
  ['model', 'https://example.invalid/m.glb', "the object could not be loaded: model https://example.invalid/m.glb is not on this page's origin"],
] as const) {
  test(`?${param}=${value} is refused with a message and never fetched`, async ({ page }) => {
    const requests = recordRequests(page);
    await page.goto(`/?autoplay=0&${param}=${encodeURIComponent(value)}`);
    await expect(page.locator('#message')).toContainText(message, { timeout: 60000 });
    expect(requests.offOrigin()).toEqual([]);
  });
}
