// `npm run bench`'s table (console) and report (bench.json, bench.md).
import fs from 'node:fs';
import path from 'node:path';
import type { MachineInfo } from '../eval/runEval';
import type { BenchOptions, BenchResult, PrefilterRow } from './runBench';

const mb = (bytes: number) => `${(bytes / 1e6).toFixed(2)} MB`;
const pct = (x: number) => `${(100 * x).toFixed(2)}%`;

const scene = (file: string) => file.replace(/_1k\.hdr$/, '');
const worst = (v: number[]) => Math.max(...v);
const mean = (v: number[]) => v.reduce((x, y) => x + y, 0) / v.length;

/** Ours stage by stage, as one line: "mips 94, tiles 33, .." (ms). */
export const stagesText = (stagesMs: Record<string, number>) => Object.entries(stagesMs).map(([k, v]) => `${k} ${v.toFixed(0)}`).join(', ');

/** The headline rows of the prefilter comparison: time and error summary per scene and size. */
export function prefilterLines(rows: PrefilterRow[]): string[] {
  const lines: string[] = [];
  for (const p of rows) {
    lines.push(`| prefilter, ${scene(p.scene)}, ${p.size}px cube (median) | ${p.oursMs.toFixed(1)} ms (output ${p.oursOutputSize}px; error mean ${pct(mean(p.oursError))}, max ${pct(worst(p.oursError))}) | three.js PMREM ${p.pmremMs.toFixed(1)} ms (output ${p.pmremOutputSize}px; error mean ${pct(mean(p.pmremError))}, max ${pct(worst(p.pmremError))}) | ours ${p.speedup.toFixed(2)}x faster; error mean ${(mean(p.oursError) / mean(p.pmremError)).toFixed(2)}x, max ${(worst(p.oursError) / worst(p.pmremError)).toFixed(2)}x PMREM's |`);
    lines.push(`| ours by stage, ${scene(p.scene)}, ${p.size}px (each finished before the next) | ${stagesText(p.oursStagesMs)} ms | | |`);
    lines.push(`| all IBL after a build, ${scene(p.scene)}, ${p.size}px (mips, SH9, irradiance cube, prefilter) | ${p.oursIblMs.toFixed(1)} ms | PMREM ${p.pmremMs.toFixed(1)} ms | ${(p.pmremMs / p.oursIblMs).toFixed(2)}x |`);
  }
  return lines;
}

/** Error per roughness, both methods, every scene and size. */
export function prefilterErrorTable(rows: PrefilterRow[]): string[] {
  return [
    '| scene | size | roughness | ours | three.js PMREM |',
    '|---|---|---|---|---|',
    ...rows.flatMap((p) => p.roughness.map((rough, k) => `| ${scene(p.scene)} | ${p.size} | ${rough.toFixed(2)} | ${pct(p.oursError[k]!)} | ${pct(p.pmremError[k]!)} |`)),
  ];
}

export function benchLines(r: BenchResult): string[] {
  const lines: string[] = [];
  lines.push('| measurement | lumicap | baseline | ratio (headline) |', '|---|---|---|---|');
  lines.push(...prefilterLines(r.prefilter));
  const { on, off } = r.replay;
  lines.push(`| replay frame time, capture on vs off (mean) | ${on.meanFrameMs.toFixed(2)} ms | ${off.meanFrameMs.toFixed(2)} ms | ${r.replay.meanRatio.toFixed(2)}x |`);
  lines.push(`| replay frame time, capture on vs off (median) | ${on.medianFrameMs.toFixed(2)} ms | ${off.medianFrameMs.toFixed(2)} ms | ${r.replay.medianRatio.toFixed(2)}x |`);
  const noDrift = r.replay.onDriftOff;
  lines.push(`| replay frame time, capture on: drift correction on (${on.registered} images registered in the worker, ${on.refused} refused) vs off (mean) | ${on.meanFrameMs.toFixed(2)} ms | ${noDrift.meanFrameMs.toFixed(2)} ms | ${(on.meanFrameMs / noDrift.meanFrameMs).toFixed(2)}x |`);
  lines.push(`| replay frame time, capture on: drift correction on vs off (median) | ${on.medianFrameMs.toFixed(2)} ms | ${noDrift.medianFrameMs.toFixed(2)} ms | ${(on.medianFrameMs / noDrift.medianFrameMs).toFixed(2)}x |`);
  const sh = r.replay.shadow;
  lines.push(`| replay frame time, capture on (nothing kept): shadow on the floor on vs off (mean) | ${sh.on.meanFrameMs.toFixed(2)} ms | ${sh.off.meanFrameMs.toFixed(2)} ms | ${(sh.on.meanFrameMs / sh.off.meanFrameMs).toFixed(2)}x |`);
  lines.push(`| replay frame time, capture on (nothing kept): shadow on the floor on vs off (median) | ${sh.on.medianFrameMs.toFixed(2)} ms | ${sh.off.medianFrameMs.toFixed(2)} ms | ${(sh.on.medianFrameMs / sh.off.medianFrameMs).toFixed(2)}x |`);
  const sync = r.replay.onSyncReadback;
  lines.push(`| replay longest frame, capture on: asynchronous vs synchronous map copies | ${on.longestFrameMs.toFixed(1)} ms (p99 ${on.p99FrameMs.toFixed(1)}) | ${sync.longestFrameMs.toFixed(1)} ms (p99 ${sync.p99FrameMs.toFixed(1)}) | ${(on.longestFrameMs / sync.longestFrameMs).toFixed(2)}x |`);
  lines.push(`| replay, capture on: the longest a frame spent copying built maps to the CPU, asynchronous vs synchronous | ${on.longestCopyMs.toFixed(2)} ms | ${sync.longestCopyMs.toFixed(2)} ms | ${(on.longestCopyMs / Math.max(sync.longestCopyMs, 1e-9)).toFixed(3)}x |`);
  const steps = (x: typeof on) => `request ${x.longestCopyStepMs.request.toFixed(1)}, read ${x.longestCopyStepMs.read.toFixed(1)}, a face's conversion ${x.longestCopyStepMs.convert.toFixed(1)} ms`;
  lines.push(`| replay, capture on: the same by step, asynchronous vs synchronous | ${steps(on)} | ${steps(sync)} | - |`);
  lines.push(`| replay, capture on: the longest whole frame among those with copy work (${on.copyFrames} asynchronous, ${sync.copyFrames} synchronous) | ${on.longestCopyFrameMs.toFixed(1)} ms | ${sync.longestCopyFrameMs.toFixed(1)} ms | ${(on.longestCopyFrameMs / Math.max(sync.longestCopyFrameMs, 1e-9)).toFixed(2)}x |`);
  const sx = r.replay.onSyncExtraction;
  lines.push(`| replay, capture on: the longest whole frame among those extracting or finishing a build (${on.extractionFrames} deferred, ${sx.extractionFrames} synchronous extraction reads) | ${on.longestExtractionFrameMs.toFixed(1)} ms | ${sx.longestExtractionFrameMs.toFixed(1)} ms | ${(on.longestExtractionFrameMs / Math.max(sx.longestExtractionFrameMs, 1e-9)).toFixed(2)}x |`);
  const xsteps = (x: typeof on) => `extract ${x.longestExtractionStepMs.extract.toFixed(1)}, finish ${x.longestExtractionStepMs.finish.toFixed(1)} ms`;
  lines.push(`| replay, capture on: the longest extraction steps, deferred (${on.extractionReads.collected} reads collected, ${on.extractionReads.waited} waited for the GPU) vs synchronous | ${xsteps(on)} | ${xsteps(sx)} | - |`);
  const ph = r.replay.phone;
  const pm = r.replay.phoneMainSolves;
  lines.push(`| replay as a phone's camera (exposures and response from the pixels), capture and drift correction on vs capture off (mean) | ${ph.meanFrameMs.toFixed(2)} ms | ${off.meanFrameMs.toFixed(2)} ms | ${(ph.meanFrameMs / off.meanFrameMs).toFixed(2)}x |`);
  lines.push(`| the same (median) | ${ph.medianFrameMs.toFixed(2)} ms | ${off.medianFrameMs.toFixed(2)} ms | ${(ph.medianFrameMs / off.medianFrameMs).toFixed(2)}x |`);
  lines.push(`| phone replay: radiometry solves in the worker (${ph.radiometrySolves}) vs on the main thread (${pm.radiometrySolves}), mean / median / longest frame | ${ph.meanFrameMs.toFixed(2)} / ${ph.medianFrameMs.toFixed(2)} / ${ph.longestFrameMs.toFixed(0)} ms | ${pm.meanFrameMs.toFixed(2)} / ${pm.medianFrameMs.toFixed(2)} / ${pm.longestFrameMs.toFixed(0)} ms | ${(ph.meanFrameMs / pm.meanFrameMs).toFixed(2)}x / ${(ph.medianFrameMs / pm.medianFrameMs).toFixed(2)}x / ${(ph.longestFrameMs / pm.longestFrameMs).toFixed(2)}x |`);
  lines.push(`| phone replay: the main thread's calls into OpenCV during the replay (after the start-up self-check), solves in the worker vs on the main thread | ${ph.mainThreadOpenCvCalls} | ${pm.mainThreadOpenCvCalls} | - |`);
  lines.push(`| replay throughput, unthrottled (session s per wall s) | ${on.throughput.toFixed(2)} (capture on) | ${off.throughput.toFixed(2)} (capture off) | ${(on.throughput / off.throughput).toFixed(2)}x |`);
  lines.push(`| full probe rebuild (${r.rebuild.images} images, face ${r.rebuild.faceSize}: accumulate, extract, mips, SH9, irradiance, prefilter) | ${r.rebuild.medianMs.toFixed(0)} ms | PMREM ${r.prefilter.find((p) => p.size === r.rebuild.faceSize)?.pmremMs.toFixed(0) ?? '-'} ms | ${r.rebuild.ratioToPmrem === null ? '-' : `${r.rebuild.ratioToPmrem.toFixed(2)}x PMREM's time`} |`);
  lines.push(`| the same rebuild, hole fill '${r.rebuild.fill}' vs the thesis's flat ambient fill | ${r.rebuild.medianMs.toFixed(0)} ms | ${r.rebuild.flatFillMedianMs.toFixed(0)} ms | ${(r.rebuild.medianMs / r.rebuild.flatFillMedianMs).toFixed(2)}x |`);
  lines.push(`| core per-frame decision (${r.core.frames} frames) | wasm ${r.core.wasmNsPerFrame.toFixed(0)} ns | native ${r.core.nativeNsPerFrame.toFixed(0)} ns | wasm ${r.core.ratio.toFixed(2)}x native |`);
  lines.push(`| ECC alignment ${r.ecc.size}x${r.ecc.size}, homography (median of ${r.ecc.repetitions}) | wasm ${r.ecc.wasmMs.toFixed(2)} ms | native OpenCV ${r.ecc.nativeMs.toFixed(2)} ms | wasm ${r.ecc.ratio.toFixed(2)}x native (warps agree to ${r.ecc.warpDifferencePx.toExponential(1)} px) |`);
  const d = r.download;
  lines.push(`| download: core wasm + JS, raw | ${mb(d.coreTotal.raw)} (${mb(d.coreWasm.raw)} + ${mb(d.coreJs.raw)}) | ${d.opencvJs ? `opencv.js ${mb(d.opencvJs.raw)}` : d.opencvNote} | ${d.ratioRaw === null ? '-' : `${d.ratioRaw.toFixed(2)}x smaller`} |`);
  lines.push(`| download: core wasm + JS, gzip -9 | ${mb(d.coreTotal.gzip)} | ${d.opencvJs ? `opencv.js ${mb(d.opencvJs.gzip)}` : '-'} | ${d.ratioGzip === null ? '-' : `${d.ratioGzip.toFixed(2)}x smaller`} |`);
  return lines;
}

export function writeBenchReport(outDir: string, r: BenchResult, options: BenchOptions, machine: MachineInfo, command: string): { json: string; markdown: string } {
  fs.mkdirSync(outDir, { recursive: true });
  const json = path.join(outDir, 'bench.json');
  fs.writeFileSync(json, `${JSON.stringify({ command, machine, options, result: r }, null, 1)}\n`);
  const md = [
    '# lumicap benchmarks',
    '',
    `Command: \`${command}\`. Machine: ${machine.cpu} (${machine.cores} cores), ${machine.os}, ${machine.browser}, WebGL on ${machine.glRenderer}, Node ${machine.node}.`,
    '',
    ...benchLines(r),
    '',
    '## Prefilter quality at known speed',
    '',
    `Relative RMSE (RGB) against a brute-force GGX convolution of the same half-float cube (every source texel weighted by the lobe, n = v = r), at ${6 * options.grid * options.grid} directions (${options.grid}x${options.grid} per face). Both read as shading reads them: ours at web/src/common/specularLod.ts's LOD (between two of its levels at most roughnesses); PMREM at three.js's roughnessToMip LOD, as its materials do. Panoramas: ${options.prefilterScenes.join(', ')}.`,
    '',
    ...prefilterErrorTable(r.prefilter),
    '',
    '## How each figure is taken',
    '',
    '- Prefilter: the same page, each method in its own WebGL2 context; median of the runs after one warm-up; every run ends with gl.finish() and a one-texel readback of the last level. Ours = the solid-angle mip chain, the compact sources, 6 specular levels x 6 faces (filtered importance sampling for r < 0.4, integration over the 16-px mip above; a 128-px specular cube at most, the mirror read from the radiance cube) and the irradiance cube (the read\'s r = 1 node). PMREM = `PMREMGenerator.fromCubemap` of a float CubeTexture holding the same values (its output is at least 256 px: three\'s minimum). The source cube of both is made from the panorama by area integration.',
    '- Longest frame: the capture-on replay twice, built maps copied to the CPU asynchronously (`readback=async`: a pixel buffer and a fence) (the default) and with synchronous readPixels (`readback=sync`, the first version).',
    '- Replay: the app playing the session at `speed=max` with the Lantern drawn, `capture=off` vs `capture=hdr` (and `capture=hdr&drift=off`: the pose-drift correction, whose registrations run in a worker, off); frame times from the app\'s per-frame clock (includes decoding, drawing and, with capture on, core decisions, image storage and builds spread over frames). The player yields with setTimeout(0) between frames in both runs.',
    '- Rebuild: after the capture-on replay, `buildNow` of the probe with the most kept images (everything a rebuild does, in one go), gl.finish() and a readback; median.',
    '- Core and ECC: Node (wasm through the real bindings) and the same C++ built natively (CMake Release), same inputs.',
    '- Download: the browser build of the core (web/generated/lumicap_core.wasm + .mjs), gzip level 9, against opencv.js of @techstark/opencv-js@4.5.2.',
    '',
  ];
  const markdown = path.join(outDir, 'bench.md');
  fs.writeFileSync(markdown, `${md.join('\n')}\n`);
  return { json, markdown };
}
