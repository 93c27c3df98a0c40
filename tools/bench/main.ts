// npm run bench [-- --smoke] [--out DIR] [--only prefilter|replay|copies] [--scenes a.hdr,b.hdr] [--sizes 128,256] [--mip-chain generate-mipmap|box|tent] [--compact-sources lights|off]
// Speed, side by side in one run (tools/bench/runBench.ts says what each figure is):
// prints a table and writes bench.json and bench.md (default build/reports/bench).
// `npm run bench` builds first.
import fs from 'node:fs';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { openLab } from '../lib/chromium.mjs';
import { serveStatic } from '../lib/static-server.mjs';
import { machineInfo } from '../eval/runEval';
import { benchLines, prefilterErrorTable, prefilterLines, writeBenchReport } from './report';
import { FULL_BENCH, SMOKE_BENCH, comparePrefilters, compareCopies, compareReplays, runBench } from './runBench';

const root = path.resolve(import.meta.dirname, '..', '..');
const { values } = parseArgs({ options: { smoke: { type: 'boolean', default: false }, out: { type: 'string' }, only: { type: 'string' }, 'mip-chain': { type: 'string' }, 'compact-sources': { type: 'string' }, scenes: { type: 'string' }, sizes: { type: 'string' } } });
if (values.only !== undefined && values.only !== 'prefilter' && values.only !== 'replay' && values.only !== 'copies') throw new Error(`--only: the parts that run alone are 'prefilter', 'replay' and 'copies', not '${values.only}'`);
const options = { ...(values.smoke ? SMOKE_BENCH : FULL_BENCH) };
// Overrides for working on the prefilter (the report states the options it ran with).
if (values['mip-chain']) options.mipChain = values['mip-chain'] as typeof options.mipChain;
if (values['compact-sources']) options.compactSources = values['compact-sources'] as typeof options.compactSources;
if (values.scenes) options.prefilterScenes = values.scenes.split(',');
if (values.sizes) options.prefilterSizes = values.sizes.split(',').map(Number);
const outDir = path.resolve(values.out ?? path.join(root, 'build', 'reports', values.smoke ? 'bench-smoke' : 'bench'));
const webRoot = path.join(root, 'build', 'web');
if (!fs.existsSync(path.join(webRoot, 'index.html'))) throw new Error('build/web is missing: run npm run build (npm run bench does it first)');

const started = Date.now();
const server = await serveStatic(webRoot);
const { browser, page, errors } = await openLab(server.url);
try {
  const machine = await machineInfo(page);
  console.log(`bench: ${machine.cpu} (${machine.cores} cores), ${machine.browser}, ${machine.glRenderer}`);
  if (values.only === 'prefilter') {
    // Just the prefilter comparison, printed (no report written): the quick loop while
    // working on the IBL.
    const rows = await comparePrefilters(page, options, (s) => console.log(`  ${s}`));
    for (const line of [...prefilterLines(rows), '', ...prefilterErrorTable(rows)]) console.log(line);
  } else if (values.only === 'replay') {
    // The replay's frame times alone, printed: capture off, on, and on without the drift correction or the shadow.
    const r = await compareReplays(page, options);
    const row = (name: string, x: typeof r.on) => console.log(`${name}: mean ${x.meanFrameMs.toFixed(2)} ms, median ${x.medianFrameMs.toFixed(2)} ms, longest ${x.longestFrameMs.toFixed(1)} ms over ${x.frames} frames; ${x.registered} images registered, ${x.refused} refused`);
    row('capture off', r.off);
    row('capture on, drift correction on', r.on);
    row('capture on, drift correction off', r.onDriftOff);
    row('capture on, nothing kept, shadow on the floor', r.shadow.on);
    row('capture on, nothing kept, no shadow', r.shadow.off);
    for (const [name, x] of [["as a phone's camera, capture on, solves in the worker", r.phone], ["as a phone's camera, capture on, solves on the main thread", r.phoneMainSolves]] as const) {
      row(name, x);
      console.log(`  ${x.radiometrySolves} radiometry solves; the main thread's OpenCV calls during the replay: ${x.mainThreadOpenCvCalls}`);
    }
    console.log(`ratios: on / off mean ${(r.on.meanFrameMs / r.off.meanFrameMs).toFixed(2)}x, median ${(r.on.medianFrameMs / r.off.medianFrameMs).toFixed(2)}x; drift on / off mean ${(r.on.meanFrameMs / r.onDriftOff.meanFrameMs).toFixed(2)}x, median ${(r.on.medianFrameMs / r.onDriftOff.medianFrameMs).toFixed(2)}x; shadow on / off mean ${(r.shadow.on.meanFrameMs / r.shadow.off.meanFrameMs).toFixed(2)}x, median ${(r.shadow.on.medianFrameMs / r.shadow.off.medianFrameMs).toFixed(2)}x`);
  } else if (values.only === 'copies') {
    // The read-backs alone: the capture-on replay as the app runs it, with synchronous map copies, and with synchronous extraction reads.
    const r = await compareCopies(page, options);
    for (const [name, x] of [['asynchronous copies, deferred extraction reads', r.async], ['synchronous copies, deferred extraction reads', r.sync], ['asynchronous copies, synchronous extraction reads', r.syncExtraction]] as const) {
      const steps = x.longestCopyStepMs;
      const xs = x.longestExtractionStepMs;
      console.log(`capture on, ${name}: longest frame ${x.longestFrameMs.toFixed(1)} ms (p99 ${x.p99FrameMs.toFixed(1)} ms) over ${x.frames} frames; longest of the ${x.copyFrames} frames with copy work ${x.longestCopyFrameMs.toFixed(1)} ms; copies at most ${x.longestCopyMs.toFixed(2)} ms of a frame (request ${steps.request.toFixed(2)}, read ${steps.read.toFixed(2)}, one face's conversion ${steps.convert.toFixed(2)} ms)`);
      console.log(`  builds: longest of the ${x.extractionFrames} frames extracting or finishing one ${x.longestExtractionFrameMs.toFixed(1)} ms; extraction steps at most ${xs.extract.toFixed(2)} ms (extract) and ${xs.finish.toFixed(2)} ms (finish); ${x.extractionReads.collected} deferred reads collected, ${x.extractionReads.waited} waited for the GPU`);
    }
  } else {
    await fullBench(page, machine);
  }
} finally {
  await browser.close();
  await server.close();
}

async function fullBench(page: Awaited<ReturnType<typeof openLab>>['page'], machine: Awaited<ReturnType<typeof machineInfo>>): Promise<void> {
  // The page's own relative URLs resolve against the static server.
  const result = await runBench(page, options, (s) => console.log(`  ${s}`));
  for (const line of benchLines(result)) console.log(line);
  const command = `npm run bench${process.argv.length > 2 ? ` -- ${process.argv.slice(2).join(' ')}` : ''}`;
  const { markdown } = writeBenchReport(outDir, result, options, machine, command);
  if (errors.length) console.log(`page errors: ${errors.join('; ')}`);
  console.log(`bench: wrote ${path.relative(root, markdown)} in ${((Date.now() - started) / 1000).toFixed(0)} s`);
}
