// Headless Debian Chromium on SwiftShader, shared by the e2e tests (playwright.config.ts),
// eval and bench: the system browser, never a Playwright browser download.
export const CHROMIUM_EXECUTABLE = '/usr/bin/chromium';

export const CHROMIUM_ARGS = [
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--no-sandbox',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
];

/** Launches the browser and opens the lab page (web/lab.html) at `url`; returns { browser, page, errors }. */
export async function openLab(url) {
  const { chromium } = await import('@playwright/test');
  const browser = await chromium.launch({ executablePath: CHROMIUM_EXECUTABLE, args: CHROMIUM_ARGS, headless: true });
  const context = await browser.newContext({ baseURL: url, viewport: { width: 800, height: 600 } });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto('/lab.html');
  await page.waitForFunction(() => document.body.dataset.ready === 'true' || !!document.body.dataset.error, null, { timeout: 120000 });
  const error = await page.evaluate(() => document.body.dataset.error ?? '');
  if (error) throw new Error(`the lab reported: ${error}`);
  return { browser, page, errors };
}
