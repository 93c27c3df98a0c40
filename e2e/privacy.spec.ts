// Camera data stays on the device (issue #19): every request the app makes while it
// replays a session, renders a synthetic one and runs live AR (emulated) goes to the
// page's own origin; links that name another origin are refused with a message, and
// nothing is fetched from there.
import { type Page, type Request, expect, test } from '@playwright/test';
import { CONTENT_SECURITY_POLICY } from '../web/src/app/contentSecurityPolicy';
import { xrTestRuntimeScript } from './helpers/bundleXrRuntime';

/** Every request of the page's context, and those that leave its origin. */
function recordRequests(page: Page): { all: string[]; offOrigin: () => string[] } {
  const all: string[] = [];
  const origin = new URL(test.info().project.use.baseURL!).origin;
  page.context().on('request', (r: Request) => all.push(r.url()));
  const local = (u: string) => u.startsWith('data:') || u.startsWith('blob:') || new URL(u).origin === origin;
  return { all, offOrigin: () => all.filter((u) => !local(u)) };
}

/** Content-Security-Policy violations the page reports (none is expected). */
// Kept across navigations: each report comes out through the console.
function recordCspViolations(page: Page): Promise<string[]> {
  const found: string[] = [];
  page.on('console', (m) => m.text().startsWith('csp-violation ') && found.push(`${page.url()}: ${m.text().slice(14)}`));
  return page
    .addInitScript(() => document.addEventListener('securitypolicyviolation', (e) => console.warn(`csp-violation ${e.violatedDirective} ${e.blockedURI} at ${e.sourceFile}:${e.lineNumber}`)))
    .then(() => found);
}

test('the production pages carry the Content-Security-Policy, without unsafe-eval, and it is enforced', async ({ page }) => {
  for (const html of ['/', '/lab.html']) {
    const text = await (await page.request.get(html)).text();
    const meta = text.match(/<meta http-equiv="Content-Security-Policy" content="([^"]+)"/);
    expect(meta?.[1]?.replaceAll('&#39;', "'"), html).toBe(CONTENT_SECURITY_POLICY);
  }
  expect(CONTENT_SECURITY_POLICY).not.toContain("'unsafe-eval'"); // 'wasm-unsafe-eval' compiles WebAssembly only
  expect(CONTENT_SECURITY_POLICY).toContain("default-src 'self'");
  await page.goto('/?autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  // Enforced, by the browser itself: an inline script, a string timer (eval) and an
  // off-origin fetch are blocked. (Code run by the test through DevTools is exempt from
  // the page's CSP, so the probes are made to run as the page's own.)
  const blocked = await page.evaluate(async () => {
    const w = window as unknown as { __inline?: number; __timer?: number };
    const s = document.createElement('script');
    s.textContent = 'window.__inline = 1';
    document.head.append(s);
    (setTimeout as unknown as (code: string, ms: number) => void)('window.__timer = 1', 0);
    await new Promise((r) => setTimeout(r, 100));
    let fetchResult = 'fetch ran';
    try {
      await fetch('https://example.invalid/x');
    } catch (e) {
      fetchResult = (e as Error).name;
    }
    return [w.__inline === 1 ? 'inline ran' : 'inline blocked', w.__timer === 1 ? 'timer ran' : 'timer blocked', fetchResult];
  });
  expect(blocked).toEqual(['inline blocked', 'timer blocked', 'TypeError']);
});

test('replay, synthetic and live AR make no request off the page origin and break no CSP rule', async ({ page }) => {
  test.setTimeout(300000);
  const requests = recordRequests(page);
  const violations = await recordCspViolations(page);
  // Replay: the bundled demo session (by URL: it does not loop), played to the end at full speed.
  await page.goto('/?session=data/sessions/demo.zip&speed=max');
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
  expect(violations).toEqual([]);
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
