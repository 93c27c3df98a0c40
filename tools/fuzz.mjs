#!/usr/bin/env node
// npm run fuzz -- [--seconds N] [--target gltf_json|gltf_glb|state_codec] [--seeds]
// Coverage-guided fuzzing (libFuzzer, with ASan and UBSan) of every parser in the
// core, one target after another (the machine has 2 cores: one heavy job at a time).
// Each target starts from its committed seeds (tests/fuzz/corpus) plus what earlier
// runs found (build/fuzz/corpus); crashes land in build/fuzz/crashes and become
// regression cases in tests/native/gltf_hostile_test.cpp or state_codec_test.cpp.
// Then the TypeScript session reader, property-based (fast-check, tests/unit/
// sessionReaderFuzz.test.ts): zip structure, manifest JSON and image headers, each for
// the same number of seconds.
// Prints and writes build/reports/fuzz.json: executions, coverage, corpus, crashes.
// --seeds rewrites the committed seed corpora (after a format change) and exits.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { buildFuzz } from './build.mjs';
import { assetsDir } from './lib/assets.mjs';
import { StepError, buildRoot, repoRoot } from './lib/common.mjs';

const TARGETS = ['gltf_json', 'gltf_glb', 'state_codec'];
// Fetched seeds beside the committed ones: the Draco and meshopt Boxes (as CMakeLists.txt's ctest run).
const EXTRA_SEEDS = { gltf_glb: [path.join(assetsDir, 'models', 'Box', 'glTF_Binary'), path.join(assetsDir, 'models', 'gltfpack', 'fuzz-seeds')] };
const TS_TARGET = 'session_reader';

function arg(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i >= 0 ? process.argv[i + 1] : fallback;
}

// libFuzzer's final stats (-print_final_stats=1) and its last status line.
export function parseFuzzerOutput(text) {
  const stat = (k) => Number(text.match(new RegExp(`stat::${k}:\\s+(\\d+)`))?.[1] ?? NaN);
  const done = [...text.matchAll(/#(\d+)\s+(?:DONE|pulse|NEW|REDUCE|INITED)\s+cov: (\d+) ft: (\d+) corp: (\d+)/g)].pop();
  return {
    executions: stat('number_of_executed_units'),
    execPerSecond: stat('average_exec_per_sec'),
    peakRssMb: stat('peak_rss_mb'),
    coverageEdges: done ? Number(done[2]) : NaN,
    features: done ? Number(done[3]) : NaN,
    corpusEntries: done ? Number(done[4]) : NaN,
    crashed: /ERROR: (AddressSanitizer|UndefinedBehaviorSanitizer|libFuzzer)|SUMMARY: /.test(text),
  };
}

async function main() {
  await buildFuzz();
  const bin = path.join(buildRoot, 'fuzz');
  if (process.argv.includes('--seeds')) {
    const r = spawnSync(path.join(bin, 'lumicap_fuzz_seeds'), [path.join(repoRoot, 'tests', 'fuzz', 'corpus')], { stdio: 'inherit' });
    process.exit(r.status ?? 1);
  }
  const seconds = Number(arg('seconds', '60'));
  if (!(seconds > 0)) throw new StepError('--seconds must be a positive number');
  const only = arg('target', null);
  if (only && !TARGETS.includes(only) && only !== TS_TARGET) throw new StepError(`unknown target ${only}: one of ${[...TARGETS, TS_TARGET].join(', ')}`);
  const results = [];
  for (const target of only ? [only].filter((t) => t !== TS_TARGET) : TARGETS) {
    const work = path.join(bin, 'corpus', target);
    const crashes = path.join(bin, 'crashes');
    fs.mkdirSync(work, { recursive: true });
    fs.mkdirSync(crashes, { recursive: true });
    console.log(`[lumicap] fuzzing ${target} for ${seconds} s`);
    const r = spawnSync(
      path.join(bin, `lumicap_fuzz_${target}`),
      [`-max_total_time=${seconds}`, '-print_final_stats=1', '-max_len=8192', '-timeout=10', '-rss_limit_mb=2048', `-artifact_prefix=${crashes}/${target}-`,
        `-dict=${path.join(repoRoot, 'tests', 'fuzz', `${target}.dict`)}`, work, path.join(repoRoot, 'tests', 'fuzz', 'corpus', target), ...(EXTRA_SEEDS[target] ?? [])],
      { encoding: 'utf8', maxBuffer: 1 << 28 },
    );
    const out = `${r.stdout}${r.stderr}`;
    const s = { target, seconds, ...parseFuzzerOutput(out), exitCode: r.status };
    if (s.crashed || r.status !== 0) console.log(out.split('\n').slice(-40).join('\n'));
    console.log(`  ${target.padEnd(12)} ${String(s.executions).padStart(11)} executions  ${s.execPerSecond}/s  cov ${s.coverageEdges} edges  ft ${s.features}  corpus ${s.corpusEntries}  peak ${s.peakRssMb} MB  ${s.crashed ? 'CRASH' : 'no crash'}`);
    results.push(s);
  }
  if (!only || only === TS_TARGET) {
    console.log(`[lumicap] fuzzing the session reader (fast-check) for ${seconds} s per property`);
    // With V8 coverage of the reader itself (@vitest/coverage-v8): lines and branches reached.
    const coverageArgs = ['--coverage.enabled', '--coverage.provider=v8', '--coverage.include=web/src/sources/sessionReader.ts', '--coverage.reporter=text', `--coverage.reportsDirectory=${path.join(buildRoot, 'fuzz', 'ts-coverage')}`];
    const r = spawnSync(path.join(repoRoot, 'node_modules', '.bin', 'vitest'), ['run', 'tests/unit/sessionReaderFuzz.test.ts', ...coverageArgs], {
      cwd: repoRoot, encoding: 'utf8', maxBuffer: 1 << 28, env: { ...process.env, LUMICAP_FUZZ_SECONDS: String(seconds) },
    });
    const out = `${r.stdout}${r.stderr}`;
    const cov = out.match(/sessionReader\.ts\s*\|\s*([\d.]+)\s*\|\s*([\d.]+)\s*\|\s*([\d.]+)\s*\|\s*([\d.]+)/);
    const coverage = cov ? { statementsPercent: Number(cov[1]), branchesPercent: Number(cov[2]), functionsPercent: Number(cov[3]), linesPercent: Number(cov[4]) } : null;
    if (coverage) console.log(`  sessionReader.ts coverage (all three properties): lines ${coverage.linesPercent}%, branches ${coverage.branchesPercent}%`);
    for (const m of out.matchAll(/fuzz session-reader\/([\w ]+): (\d+) cases/g)) {
      const s = { target: `session_reader/${m[1]}`, seconds, executions: Number(m[2]), coverage, crashed: r.status !== 0, exitCode: r.status };
      console.log(`  ${s.target.padEnd(32)} ${String(s.executions).padStart(11)} cases  ${r.status === 0 ? 'no failure' : 'FAILED'}`);
      results.push(s);
    }
    if (r.status !== 0) console.log(out.split('\n').slice(-60).join('\n'));
  }
  const reportDir = path.join(buildRoot, 'reports');
  fs.mkdirSync(reportDir, { recursive: true });
  fs.writeFileSync(path.join(reportDir, 'fuzz.json'), JSON.stringify({ when: new Date().toISOString(), results }, null, 2));
  console.log(`[lumicap] fuzz report: ${path.relative(repoRoot, path.join(reportDir, 'fuzz.json'))}`);
  process.exit(results.some((s) => s.crashed || s.exitCode !== 0) ? 1 : 0);
}

main().catch((e) => {
  console.error(`[lumicap] fuzzing failed: ${e instanceof StepError ? e.message : e.stack}`);
  process.exit(1);
});
