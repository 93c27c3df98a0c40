#!/usr/bin/env node
// npm test: set up if needed, build what is stale, then run the three layers:
//   1. native C++ tests (ctest: native, the parsers' under ASan with a short fuzz run
//      of each, and the same tests in wasm under Node)
//   2. TypeScript unit tests (vitest)
//   3. end-to-end tests in headless Debian Chromium on SwiftShader (Playwright)
// Every layer runs even if an earlier one fails; the exit code is non-zero on any
// failure, and the last line is the summary "lumicap: N passed, N failed".
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { buildAll } from './build.mjs';
import { StepError, emEnv, fmtSeconds, repoRoot } from './lib/common.mjs';
import { setup } from './setup.mjs';

const resultsDir = path.join(repoRoot, 'build', 'test-results');

function runLayer(label, cmd, args, env = process.env) {
  console.log(`\n[lumicap] test layer: ${label}`);
  const t0 = Date.now();
  const r = spawnSync(cmd, args, { cwd: repoRoot, env, stdio: ['ignore', 'pipe', 'pipe'], encoding: 'utf8', maxBuffer: 1 << 28 });
  process.stdout.write(r.stdout || '');
  process.stderr.write(r.stderr || '');
  return { status: r.status ?? 1, output: `${r.stdout || ''}${r.stderr || ''}`, ms: Date.now() - t0 };
}

function ctestCounts(output) {
  const m = output.match(/(\d+)% tests passed, (\d+) tests? failed out of (\d+)/);
  if (!m) return null;
  const failed = Number(m[2]);
  return { passed: Number(m[3]) - failed, failed };
}

function jsonCounts(file, pick) {
  try {
    return pick(JSON.parse(fs.readFileSync(file, 'utf8')));
  } catch {
    return null;
  }
}

async function main() {
  const t0 = Date.now();
  await setup();
  await buildAll();
  fs.mkdirSync(resultsDir, { recursive: true });

  const layers = [];
  const native = runLayer('native C++ (ctest)', 'ctest', ['--preset', 'native']);
  layers.push({ name: 'native C++', ...native, counts: ctestCounts(native.output) });
  const fuzz = runLayer('parsers under ASan and UBSan, each fuzz target briefly (ctest)', 'ctest', ['--preset', 'fuzz']);
  layers.push({ name: 'parsers (ASan)', ...fuzz, counts: ctestCounts(fuzz.output) });
  const wasm = runLayer('C++ tests built to wasm, under Node (ctest)', 'ctest', ['--preset', 'wasm'], emEnv);
  layers.push({ name: 'wasm C++', ...wasm, counts: ctestCounts(wasm.output) });

  const unitJson = path.join(resultsDir, 'unit.json');
  const unit = runLayer('TypeScript unit (vitest)', path.join(repoRoot, 'node_modules', '.bin', 'vitest'), ['run', '--reporter=default', '--reporter=json', `--outputFile.json=${unitJson}`]);
  layers.push({ name: 'TypeScript unit', ...unit, counts: jsonCounts(unitJson, (j) => ({ passed: j.numPassedTests, failed: j.numFailedTests })) });

  const e2eJson = path.join(resultsDir, 'e2e.json');
  fs.rmSync(e2eJson, { force: true });
  const e2e = runLayer('end-to-end (Playwright, headless Chromium)', path.join(repoRoot, 'node_modules', '.bin', 'playwright'), ['test']);
  layers.push({ name: 'e2e', ...e2e, counts: jsonCounts(e2eJson, (j) => ({ passed: j.stats.expected, failed: j.stats.unexpected + (j.stats.flaky || 0) })) });

  let passed = 0;
  let failed = 0;
  console.log('\n[lumicap] test summary');
  for (const l of layers) {
    // A layer that exited non-zero without countable failures still counts as one failure.
    const c = l.counts ?? { passed: 0, failed: 0 };
    const layerFailed = l.status !== 0 ? Math.max(c.failed, 1) : c.failed;
    const noTests = l.status === 0 && c.passed === 0;
    passed += c.passed;
    failed += layerFailed + (noTests ? 1 : 0);
    console.log(`  ${l.name.padEnd(16)} ${String(c.passed).padStart(4)} passed ${String(layerFailed).padStart(3)} failed  ${fmtSeconds(l.ms)}${noTests ? '  (ran no test: counted as a failure)' : ''}`);
  }
  console.log(`[lumicap] total time ${fmtSeconds(Date.now() - t0)}`);
  console.log(`lumicap: ${passed} passed, ${failed} failed`);
  process.exit(failed === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(`\n[lumicap] tests could not run: ${e instanceof StepError ? e.message : e.stack}`);
  console.log('lumicap: 0 passed, 1 failed');
  process.exit(1);
});
