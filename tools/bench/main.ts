// npm run bench [-- --smoke] [--out DIR]
// Speed, side by side in one run (tools/bench/runBench.ts says what each figure is):
// prints a table and writes bench.json and bench.md (default build/reports/bench).
// `npm run bench` builds first.
import fs from 'node:fs';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { openLab } from '../lib/chromium.mjs';
import { serveStatic } from '../lib/static-server.mjs';
import { machineInfo } from '../eval/runEval';
import { benchLines, writeBenchReport } from './report';
import { FULL_BENCH, SMOKE_BENCH, runBench } from './runBench';

const root = path.resolve(import.meta.dirname, '..', '..');
const { values } = parseArgs({ options: { smoke: { type: 'boolean', default: false }, out: { type: 'string' } } });
const options = values.smoke ? SMOKE_BENCH : FULL_BENCH;
const outDir = path.resolve(values.out ?? path.join(root, 'build', 'reports', values.smoke ? 'bench-smoke' : 'bench'));
const webRoot = path.join(root, 'build', 'web');
if (!fs.existsSync(path.join(webRoot, 'index.html'))) throw new Error('build/web is missing: run npm run build (npm run bench does it first)');

const started = Date.now();
const server = await serveStatic(webRoot);
const { browser, page, errors } = await openLab(server.url);
try {
  const machine = await machineInfo(page);
  console.log(`bench: ${machine.cpu} (${machine.cores} cores), ${machine.browser}, ${machine.glRenderer}`);
  // The page's own relative URLs resolve against the static server.
  const result = await runBench(page, options, (s) => console.log(`  ${s}`));
  for (const line of benchLines(result)) console.log(line);
  const command = `npm run bench${process.argv.length > 2 ? ` -- ${process.argv.slice(2).join(' ')}` : ''}`;
  const { markdown } = writeBenchReport(outDir, result, options, machine, command);
  if (errors.length) console.log(`page errors: ${errors.join('; ')}`);
  console.log(`bench: wrote ${path.relative(root, markdown)} in ${((Date.now() - started) / 1000).toFixed(0)} s`);
} finally {
  await browser.close();
  await server.close();
}
