#!/usr/bin/env node
// Per-frame cost of the core's capture decision: wasm (under Node, through the real
// shared-array path the app uses) against the same C++ built natively, on the same
// trajectory formula (tools/native/bench_core.cpp). Prints a table and one JSON line.
// Usage: node tools/bench/core-per-frame.mjs [frames]   (default 200000)
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { repoRoot } from '../lib/common.mjs';

const frames = Number(process.argv[2] || 200000);
const generated = path.join(repoRoot, 'web', 'generated');
const factory = createRequire(import.meta.url)(path.join(generated, 'lumicap_core_node.cjs'));
const core = await factory({ wasmBinary: fs.readFileSync(path.join(generated, 'lumicap_core_node.wasm')) });

// Quaternion helpers (x, y, z, w) matching glm::angleAxis and glm's product order.
const axisAngle = (ax, ay, az, a) => [ax * Math.sin(a / 2), ay * Math.sin(a / 2), az * Math.sin(a / 2), Math.cos(a / 2)];
const mul = (p, q) => [
  p[3] * q[0] + p[0] * q[3] + p[1] * q[2] - p[2] * q[1],
  p[3] * q[1] - p[0] * q[2] + p[1] * q[3] + p[2] * q[0],
  p[3] * q[2] + p[0] * q[1] - p[1] * q[0] + p[2] * q[3],
  p[3] * q[3] - p[0] * q[0] - p[1] * q[1] - p[2] * q[2],
];

function runWasm(n) {
  const s = new core.CaptureScheduler(core.defaultSchedulerConfig());
  const layout = core.frameLayout();
  const at = Object.fromEntries(layout.input.map((name, i) => [name, i]));
  const keepAt = layout.output.indexOf('keep');
  let input = s.inputView();
  let output = s.outputView();
  const fx = 320 / Math.tan((32 * Math.PI) / 180);
  let kept = 0;
  // The whole loop is timed, trajectory maths included, as in the native half.
  const t0 = performance.now();
  for (let i = 0; i < n; i++) {
    const t = i / 30;
    const q = mul(mul(axisAngle(0, 1, 0, 0.9 * t), axisAngle(1, 0, 0, 0.5 * Math.sin(0.37 * t))), axisAngle(0, 0, 1, 0.2 * Math.sin(0.9 * t)));
    const known = i % 2 === 0;
    if (input.length === 0) input = s.inputView();
    input[at.timestampSeconds] = t;
    input[at.imageId] = i;
    input[at.px] = 1.2 * Math.sin(0.05 * t);
    input[at.py] = 1.5;
    input[at.pz] = 1.2 * Math.cos(0.07 * t);
    input[at.qx] = q[0];
    input[at.qy] = q[1];
    input[at.qz] = q[2];
    input[at.qw] = q[3];
    input[at.fx] = fx;
    input[at.fy] = fx;
    input[at.cx] = 320;
    input[at.cy] = 240;
    input[at.width] = 640;
    input[at.height] = 480;
    input[at.exposureSeconds] = known ? 2 ** (Math.sin(0.13 * t) * 3) / 60 : 0;
    input[at.iso] = 0;
    input[at.exposureSource] = known ? 1 : 0;
    input[at.canSetExposure] = 1;
    s.onFrame();
    if (output.length === 0) output = s.outputView();
    kept += output[keepAt];
  }
  const busy = performance.now() - t0;
  const probes = s.probeCount();
  s.delete();
  return { frames: n, nsPerFrame: (busy * 1e6) / n, kept, probes };
}

runWasm(Math.min(frames, 20000)); // warm-up (JIT, memory growth)
const wasm = runWasm(frames);
const nativeBin = path.join(repoRoot, 'build', 'native', 'lumicap_bench_core');
const native = JSON.parse(execFileSync(nativeBin, [String(frames)], { encoding: 'utf8' }).trim());
const result = { frames, wasmNsPerFrame: wasm.nsPerFrame, nativeNsPerFrame: native.nsPerFrame, ratio: wasm.nsPerFrame / native.nsPerFrame, keptWasm: wasm.kept, keptNative: native.kept, probes: wasm.probes };
console.log('core per-frame decision (onFrame), same trajectory, same C++');
console.log(`  wasm (Node ${process.version}, shared Float64Array path): ${wasm.nsPerFrame.toFixed(0)} ns/frame`);
console.log(`  native (g++, CMake Release -O3):             ${native.nsPerFrame.toFixed(0)} ns/frame`);
console.log(`  ratio wasm / native: ${result.ratio.toFixed(2)}   frames kept: wasm ${wasm.kept}, native ${native.kept}`);
console.log(JSON.stringify(result));
