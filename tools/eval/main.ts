// npm run eval [-- --smoke] [--out DIR] [--scenes id,id] [--duration S] [--export (each scene's evaluated probes as files, in probes/)] [--compact-sources lights|off] [--solves worker|main] [--drift-model graph|independent]
// Capture quality against ground truth: synthetic sessions through the real pipeline in
// headless Chromium; prints a table and writes eval.json, eval.md, coverage.svg and
// images to the output folder (default build/reports/eval). `npm run eval` builds first.
import fs from 'node:fs';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { openLab } from '../lib/chromium.mjs';
import { serveStatic } from '../lib/static-server.mjs';
import { printTable, writeReport } from './report';
import { EVAL_SCENES, FULL_SETTINGS, SMOKE_SCENES, SMOKE_SETTINGS, machineInfo, runEval } from './runEval';

const root = path.resolve(import.meta.dirname, '..', '..');
const { values } = parseArgs({ options: { smoke: { type: 'boolean', default: false }, out: { type: 'string' }, scenes: { type: 'string' }, duration: { type: 'string' }, export: { type: 'boolean', default: false }, 'compact-sources': { type: 'string' }, solves: { type: 'string' }, 'drift-model': { type: 'string' } } });
const settings = { ...(values.smoke ? SMOKE_SETTINGS : FULL_SETTINGS), exportProbes: values.export };
if (values['compact-sources'] !== undefined) {
  if (values['compact-sources'] !== 'lights' && values['compact-sources'] !== 'off') throw new Error(`--compact-sources: 'lights' or 'off', not '${values['compact-sources']}'`);
  settings.compactSources = values['compact-sources'];
}
if (values.solves !== undefined) {
  if (values.solves !== 'worker' && values.solves !== 'main') throw new Error(`--solves: 'worker' or 'main', not '${values.solves}'`);
  settings.radiometryThread = values.solves;
}
if (values['drift-model'] !== undefined) {
  if (values['drift-model'] !== 'graph' && values['drift-model'] !== 'independent') throw new Error(`--drift-model: 'graph' or 'independent', not '${values['drift-model']}'`);
  settings.driftModel = values['drift-model'];
}
if (values.duration !== undefined) {
  settings.durationSeconds = Number(values.duration);
  if (!(settings.durationSeconds > 0 && settings.durationSeconds <= 600)) throw new Error(`--duration ${values.duration} must be in (0, 600] seconds`);
}
let scenes = values.smoke ? SMOKE_SCENES : EVAL_SCENES;
if (values.scenes) {
  const wanted = values.scenes.split(',');
  const unknown = wanted.filter((id) => !scenes.some((s) => s.id === id));
  if (unknown.length) throw new Error(`unknown scene(s) ${unknown.join(', ')}; known: ${scenes.map((s) => s.id).join(', ')}`);
  scenes = scenes.filter((s) => wanted.includes(s.id));
}
const outDir = path.resolve(values.out ?? path.join(root, 'build', 'reports', values.smoke ? 'eval-smoke' : 'eval'));
const webRoot = path.join(root, 'build', 'web');
if (!fs.existsSync(path.join(webRoot, 'index.html'))) throw new Error('build/web is missing: run npm run build (npm run eval does it first)');

const started = Date.now();
const server = await serveStatic(webRoot);
const { browser, page, errors } = await openLab(server.url);
try {
  const machine = await machineInfo(page);
  console.log(`eval: ${scenes.length} scene(s), ${settings.durationSeconds} s each, face ${settings.faceSize}; ${machine.cpu}, ${machine.browser}, ${machine.glRenderer}`);
  const results = await runEval(page, scenes, settings);
  printTable(results);
  const command = `npm run eval${process.argv.length > 2 ? ` -- ${process.argv.slice(2).join(' ')}` : ''}`;
  // --export: each scene's evaluated probes as files (and the truth), beside the report.
  for (const r of results) {
    for (const [method, files] of Object.entries(r.exports ?? {})) {
      const dir = path.join(outDir, 'probes', r.spec.id, method);
      fs.mkdirSync(dir, { recursive: true });
      for (const f of files) fs.writeFileSync(path.join(dir, f.name), Buffer.from(f.base64, 'base64'));
    }
    if (r.exports) console.log(`eval: ${r.spec.id}: exported ${Object.keys(r.exports).join(', ')} to ${path.relative(root, path.join(outDir, 'probes', r.spec.id))}`);
    delete r.exports; // files, not report figures
  }
  const { json, markdown } = writeReport(outDir, results, machine, command);
  if (errors.length) console.log(`page errors: ${errors.join('; ')}`);
  console.log(`eval: wrote ${path.relative(root, markdown)} and ${path.relative(root, json)} in ${((Date.now() - started) / 1000).toFixed(0)} s`);
} finally {
  await browser.close();
  await server.close();
}
