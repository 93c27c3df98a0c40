#!/usr/bin/env node
// npm run fuzz -- [--seconds N] [--target gltf_json|gltf_glb|state_codec] [--seeds]
// Coverage-guided fuzzing (libFuzzer, with ASan and UBSan) of every parser in the
// core, one target after another (the machine has 2 cores: one heavy job at a time).
// Each target starts from its committed seeds (tests/fuzz/corpus) plus what earlier
// runs found (build/fuzz/corpus); crashes land in build/fuzz/crashes and become
// regression cases in tests/native/gltf_hostile_test.cpp or state_codec_test.cpp.
// Prints and writes build/reports/fuzz.json: executions, coverage, corpus, crashes.
// --seeds rewrites the committed seed corpora (after a format change) and exits.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { buildFuzz } from './build.mjs';
import { StepError, buildRoot, repoRoot } from './lib/common.mjs';

const TARGETS = ['gltf_json', 'gltf_glb', 'state_codec'];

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
  if (only && !TARGETS.includes(only)) throw new StepError(`unknown target ${only}: one of ${TARGETS.join(', ')}`);
  const results = [];
  for (const target of only ? [only] : TARGETS) {
    const work = path.join(bin, 'corpus', target);
    const crashes = path.join(bin, 'crashes');
    fs.mkdirSync(work, { recursive: true });
    fs.mkdirSync(crashes, { recursive: true });
    console.log(`[lumicap] fuzzing ${target} for ${seconds} s`);
    const r = spawnSync(
      path.join(bin, `lumicap_fuzz_${target}`),
      [`-max_total_time=${seconds}`, '-print_final_stats=1', '-max_len=8192', '-timeout=10', '-rss_limit_mb=2048', `-artifact_prefix=${crashes}/${target}-`,
        `-dict=${path.join(repoRoot, 'tests', 'fuzz', `${target}.dict`)}`, work, path.join(repoRoot, 'tests', 'fuzz', 'corpus', target)],
      { encoding: 'utf8', maxBuffer: 1 << 28 },
    );
    const out = `${r.stdout}${r.stderr}`;
    const s = { target, seconds, ...parseFuzzerOutput(out), exitCode: r.status };
    if (s.crashed || r.status !== 0) console.log(out.split('\n').slice(-40).join('\n'));
    console.log(`  ${target.padEnd(12)} ${String(s.executions).padStart(11)} executions  ${s.execPerSecond}/s  cov ${s.coverageEdges} edges  ft ${s.features}  corpus ${s.corpusEntries}  peak ${s.peakRssMb} MB  ${s.crashed ? 'CRASH' : 'no crash'}`);
    results.push(s);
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
