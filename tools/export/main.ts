// npm run export -- --session FILE.zip [--out DIR] [--format zip|hdr|exr|ktx2] [--query '...']
// Replays a recorded session through the built app (headless Chromium, the same capture
// as the page) and writes its lighting: by default every lit probe in every format with
// a sidecar each (web/src/export/probeExport.ts says what each file holds), unpacked into
// DIR (default build/exports/<session name>/) beside the zip itself.
// --query adds page parameters (capture options: face=, budget=, fill=, ...).
import fs from 'node:fs';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { chromium } from '@playwright/test';
import { unzipSync } from 'fflate';
import type { LumicapPageApi } from '../../web/src/app/automation';
import { CHROMIUM_ARGS, CHROMIUM_EXECUTABLE } from '../lib/chromium.mjs';
import { serveStatic } from '../lib/static-server.mjs';

declare global {
  interface Window {
    lumicap?: LumicapPageApi;
  }
}

const root = path.resolve(import.meta.dirname, '..', '..');
const { values } = parseArgs({ options: { session: { type: 'string' }, out: { type: 'string' }, format: { type: 'string', default: 'zip' }, query: { type: 'string', default: '' } } });
if (!values.session) throw new Error('--session FILE.zip is required (a lumicap session, web/src/sources/session-format-v1.md)');
const format = values.format as 'zip' | 'hdr' | 'exr' | 'ktx2';
if (!['zip', 'hdr', 'exr', 'ktx2'].includes(format)) throw new Error(`--format ${format}: expected zip, hdr, exr or ktx2`);
const sessionPath = path.resolve(values.session);
const outDir = path.resolve(values.out ?? path.join(root, 'build', 'exports', path.basename(sessionPath, '.zip')));
const webRoot = path.join(root, 'build', 'web');
if (!fs.existsSync(path.join(webRoot, 'index.html'))) throw new Error('build/web is missing: run npm run build (npm run export does it first)');

const server = await serveStatic(webRoot);
const browser = await chromium.launch({ executablePath: CHROMIUM_EXECUTABLE, args: CHROMIUM_ARGS, headless: true });
try {
  const page = await (await browser.newContext({ baseURL: server.url })).newPage();
  page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
  await page.goto(`/?autoplay=0&model=none&speed=max${values.query ? `&${values.query}` : ''}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const started = Date.now();
  await page.locator('#session-file').setInputFiles(sessionPath);
  await page.waitForFunction(() => document.body.dataset.playback === 'ended' || document.body.dataset.error, null, { timeout: 0 });
  const error = await page.evaluate(() => document.body.dataset.error ?? null);
  if (error) throw new Error(`the app could not replay the session: ${error}`);
  const state = await page.evaluate(() => window.lumicap!.state());
  const { name, base64 } = await page.evaluate((what) => window.lumicap!.exportLighting(what), format);
  const bytes = Buffer.from(base64, 'base64');
  fs.mkdirSync(outDir, { recursive: true });
  fs.writeFileSync(path.join(outDir, name), bytes);
  const written = [name];
  if (format === 'zip') {
    for (const [file, data] of Object.entries(unzipSync(new Uint8Array(bytes)))) {
      fs.writeFileSync(path.join(outDir, file), data);
      written.push(file);
    }
  }
  console.log(`export: ${path.basename(sessionPath)} replayed in ${((Date.now() - started) / 1000).toFixed(1)} s (${state.capture?.builds.length ?? 0} builds, lit probes ${(state.capture?.litProbes ?? []).join(', ') || 'none'})`);
  console.log(`export: wrote ${written.length} files to ${path.relative(process.cwd(), outDir) || '.'}: ${written.join(', ')}`);
} finally {
  await browser.close();
  await server.close();
}
