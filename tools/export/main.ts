// npm run export -- --session FILE.zip [--out DIR] [--format zip|hdr|exr|ktx2] [--query '...']
// Replays a recorded session through the built app (headless Chromium, the same capture
// as the page) and writes its lighting: by default every lit probe in every format with
// a sidecar each (web/src/export/probeExport.ts says what each file holds), unpacked into
// DIR (default build/exports/<session name>/) beside the zip itself.
// --query adds page parameters (capture options: face=, budget=, ...).
import fs from 'node:fs';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { chromium } from '@playwright/test';
import { CHROMIUM_ARGS, CHROMIUM_EXECUTABLE } from '../lib/chromium.mjs';
import { serveStatic } from '../lib/static-server.mjs';
import { type ExportWhat, runExport } from './runExport';

const root = path.resolve(import.meta.dirname, '..', '..');
const { values } = parseArgs({ options: { session: { type: 'string' }, out: { type: 'string' }, format: { type: 'string', default: 'zip' }, query: { type: 'string', default: '' } } });
if (!values.session) throw new Error('--session FILE.zip is required (a lumicap session, web/src/sources/session-format-v1.md)');
const what = values.format as ExportWhat;
if (!['zip', 'hdr', 'exr', 'ktx2'].includes(what)) throw new Error(`--format ${what}: expected zip, hdr, exr or ktx2`);
const sessionPath = path.resolve(values.session);
if (!fs.existsSync(sessionPath)) throw new Error(`no such session file: ${sessionPath}`);
const outDir = path.resolve(values.out ?? path.join(root, 'build', 'exports', path.basename(sessionPath, '.zip')));
const webRoot = path.join(root, 'build', 'web');
if (!fs.existsSync(path.join(webRoot, 'index.html'))) throw new Error('build/web is missing: run npm run build (npm run export does it first)');

const server = await serveStatic(webRoot);
const browser = await chromium.launch({ executablePath: CHROMIUM_EXECUTABLE, args: CHROMIUM_ARGS, headless: true });
try {
  const page = await (await browser.newContext({ baseURL: server.url })).newPage();
  page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
  // keep=0: a tool run leaves nothing on the (throwaway) browser profile to restore.
  await page.goto(`/?autoplay=0&model=none&speed=max&keep=0${values.query ? `&${values.query}` : ''}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const run = await runExport(page, sessionPath, what);
  fs.mkdirSync(outDir, { recursive: true });
  for (const f of run.files) fs.writeFileSync(path.join(outDir, f.name), f.bytes);
  console.log(`export: ${path.basename(sessionPath)} replayed in ${run.seconds.toFixed(1)} s (${run.builds} builds, lit probes ${run.litProbes.join(', ') || 'none'})`);
  console.log(`export: wrote ${run.files.length} files to ${path.relative(process.cwd(), outDir) || '.'}: ${run.files.map((f) => f.name).join(', ')}`);
} finally {
  await browser.close();
  await server.close();
}
