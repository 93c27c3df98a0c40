// npm run soak [-- --minutes N] [--smoke] [--out DIR] [--web DIR (a copy of build/web, to rebuild meanwhile)]
//               [--from soak.json (the figures again from a run's samples, nothing run)]
// A long replay with capture on (tools/soak/runSoak.ts says what runs and what is
// sampled); prints the samples and the growth after warm-up, writes soak.json and
// soak.md (default build/reports/soak). `npm run soak` builds first. Numbers only: the
// one-minute run in npm test checks correctness, never a threshold on growth.
import fs from 'node:fs';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { chromium } from '@playwright/test';
import { CHROMIUM_ARGS, CHROMIUM_EXECUTABLE } from '../lib/chromium.mjs';
import { serveStatic } from '../lib/static-server.mjs';
import { FULL_SOAK, SMOKE_SOAK, type SoakResult, installGlObjectCounter, runSoak, soakGrowth, soakLines } from './runSoak';

const root = path.resolve(import.meta.dirname, '..', '..');
const { values } = parseArgs({ options: { minutes: { type: 'string' }, smoke: { type: 'boolean', default: false }, out: { type: 'string' }, web: { type: 'string' }, from: { type: 'string' } } });
const options = { ...(values.smoke ? SMOKE_SOAK : FULL_SOAK) };
if (values.minutes !== undefined) {
  options.minutes = Number(values.minutes);
  if (!(options.minutes > 0)) throw new Error('--minutes must be a positive number');
}
const outDir = path.resolve(values.out ?? path.join(root, 'build', 'reports', 'soak'));

function write(result: SoakResult, command: string): void {
  const lines = soakLines(result);
  for (const line of lines) console.log(line);
  fs.mkdirSync(outDir, { recursive: true });
  fs.writeFileSync(path.join(outDir, 'soak.json'), JSON.stringify({ when: new Date().toISOString(), command, ...result }, null, 2));
  fs.writeFileSync(path.join(outDir, 'soak.md'), `${lines.join('\n')}\n`);
  console.log(`soak: wrote ${path.relative(root, path.join(outDir, 'soak.md'))}`);
}

if (values.from) {
  const saved = JSON.parse(fs.readFileSync(values.from, 'utf8')) as SoakResult & { command: string };
  write({ ...saved, growth: soakGrowth(saved.samples, saved.options) }, saved.command);
  process.exit(0);
}
const webRoot = path.resolve(values.web ?? path.join(root, 'build', 'web'));
if (!fs.existsSync(path.join(webRoot, 'index.html'))) throw new Error('build/web is missing: run npm run build (npm run soak does it first)');

const server = await serveStatic(webRoot);
const browser = await chromium.launch({ executablePath: CHROMIUM_EXECUTABLE, args: CHROMIUM_ARGS, headless: true });
try {
  const page = await (await browser.newContext({ baseURL: server.url, viewport: { width: 800, height: 600 } })).newPage();
  await installGlObjectCounter(page);
  await page.goto(`/?autoplay=0&model=lantern&budget=${options.budgetMb}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const result = await runSoak(page, options, (s) => console.log(`  ${s}`));
  write(result, `npm run soak${process.argv.length > 2 ? ` -- ${process.argv.slice(2).join(' ')}` : ''}`);
} finally {
  await browser.close();
  await server.close();
}
