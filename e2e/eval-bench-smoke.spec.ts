// Tiny runs of `npm run eval` and `npm run bench` (the same drivers the scripts use) so
// they cannot rot. Correctness checks only: no timing is asserted.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { expect, test } from '@playwright/test';
import { openLab } from './helpers/lab';
import { writeBenchReport } from '../tools/bench/report';
import { SMOKE_BENCH, runBench } from '../tools/bench/runBench';
import { reproducibleFigures, writeReport } from '../tools/eval/report';
import { SMOKE_SCENES, SMOKE_SETTINGS, machineInfo, runEval } from '../tools/eval/runEval';
import { runExport } from '../tools/export/runExport';

test('eval smoke: every method and metric, the report, and the same figures on a second run', async ({ page }) => {
  test.setTimeout(300000);
  await openLab(page);
  const first = await runEval(page, SMOKE_SCENES, SMOKE_SETTINGS, () => {});
  // The second run also exports its probes (npm run eval -- --export): the figures must not change.
  const second = await runEval(page, SMOKE_SCENES, { ...SMOKE_SETTINGS, exportProbes: true }, () => {});
  const exported = second[0]!.exports!;
  expect(exported['truth']!.map((f) => f.name)).toEqual(['truth.hdr']);
  expect(exported['hdr-lumicap']!.map((f) => f.name.replace(/\d+/, 'N'))).toEqual(['probe-N.hdr', 'probe-N.exr', 'probe-N.ktx2', 'probe-N.json']);
  for (const r of second) {
    delete r.exports;
    delete r.settings.exportProbes;
  }
  const r = first[0]!;
  expect(r.frames).toBe(SMOKE_SETTINGS.durationSeconds * SMOKE_SETTINGS.fps);
  expect(r.probesBuilt).toBeGreaterThan(0);
  expect(r.methods.map((m) => m.method)).toEqual(['static', 'ambient', 'oracle-16-srgb8', 'sdr-thesis', 'hdr-thesis', 'hdr-lumicap', 'hdr-lumicap-sources-off', 'hdr-lumicap/fill-ambient', 'hdr-lumicap/fill-pull-push', 'hdr-lumicap/fill-shared']);
  for (const m of r.methods) {
    for (const v of [m.coverage, m.radianceLogRmseSphere, m.scale, m.irradianceRelRmse, m.specularRelRmse.r025, m.specularRelRmse.r050, m.renderDb.spheres, m.renderDb.lantern, m.peakRatio]) {
      expect(Number.isFinite(v), `${m.method}: ${JSON.stringify(m)}`).toBe(true);
    }
    expect(m.radianceLogRmse === null).toBe(m.method === 'static' || m.method === 'ambient');
  }
  const by = Object.fromEntries(r.methods.map((m) => [m.method, m]));
  // Properties the metrics must show if they measure what they say: the oracle (the
  // truth itself, only blurred and clipped) beats the static room everywhere, and HDR
  // capture beats the SDR baseline on covered texels (the capture test's finding).
  expect(by['oracle-16-srgb8']!.radianceLogRmseSphere).toBeLessThan(by['static']!.radianceLogRmseSphere);
  expect(by['oracle-16-srgb8']!.irradianceRelRmse).toBeLessThan(by['static']!.irradianceRelRmse);
  expect(by['oracle-16-srgb8']!.renderDb.spheres).toBeLessThan(by['static']!.renderDb.spheres);
  expect(by['hdr-lumicap']!.radianceLogRmse!).toBeLessThan(by['sdr-thesis']!.radianceLogRmse!);
  // The fill rows: the same images, so the same own data; other probes' maps only add
  // data (effective coverage never below the probe's own), and pull-push over the prior
  // beats one flat colour on the whole sphere.
  expect(by['hdr-lumicap/fill-shared']!.coverage).toBeGreaterThanOrEqual(by['hdr-lumicap/fill-ambient']!.coverage);
  expect(by['hdr-lumicap/fill-pull-push']!.coverage).toBe(by['hdr-lumicap/fill-ambient']!.coverage);
  expect(by['hdr-lumicap/fill-pull-push']!.radianceLogRmseSphere).toBeLessThan(by['hdr-lumicap/fill-ambient']!.radianceLogRmseSphere);
  // The auto-exposure scene also runs the phone engines (no exposure times, no response):
  // with the device's bracket calibration as the prior, the exposures and the S-curve come
  // back from the pixels far better than with the sRGB prior (the exponential ambiguity).
  const phone = Object.fromEntries(first[1]!.methods.map((m) => [m.method, m]));
  expect(first[1]!.calibration?.ok, first[1]!.calibration?.message).toBe(true);
  const calibrated = phone['hdr-lumicap-phone']!.radiometry!;
  const uncalibrated = phone['hdr-lumicap-phone-srgb-prior']!.radiometry!;
  for (const v of [calibrated.exposureErrorMedian, calibrated.exposureErrorP90, ...calibrated.responseLogRmse]) expect(Number.isFinite(v)).toBe(true);
  expect(calibrated.exposureErrorMedian).toBeLessThan(uncalibrated.exposureErrorMedian);
  expect(Math.max(...calibrated.responseLogRmse)).toBeLessThan(Math.min(...uncalibrated.responseLogRmse));
  // The drift rows: kept images' orientation errors against the truth; the engine fed the
  // true poses has none, the one without the correction registers nothing.
  expect(phone['hdr-lumicap-phone']!.orientation!.images).toBeGreaterThan(0);
  expect(phone['hdr-lumicap-phone-drift-off']!.orientation!.registered).toBe(0);
  expect(phone['hdr-lumicap-phone-drift-off']!.orientation!.usedMedian).toBe(phone['hdr-lumicap-phone-drift-off']!.orientation!.reportedMedian);
  expect(phone['hdr-lumicap-phone-clean-poses']!.orientation!.reportedMedian).toBeLessThan(1e-3);
  // Reproducible: the same seed gives the same figures (wall time aside).
  expect(JSON.stringify(reproducibleFigures(second))).toBe(JSON.stringify(reproducibleFigures(first)));
  // The report: JSON, Markdown with every method, the plot and the images.
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'lumicap-eval-'));
  const { json, markdown } = writeReport(out, first, await machineInfo(page), 'npm run eval -- --smoke');
  const md = fs.readFileSync(markdown, 'utf8');
  for (const m of r.methods) expect(md).toContain(`| ${m.method} |`);
  expect(JSON.parse(fs.readFileSync(json, 'utf8')).scenes).toHaveLength(SMOKE_SCENES.length);
  expect(fs.readFileSync(path.join(out, 'coverage.svg'), 'utf8')).toContain('<polyline');
  expect(fs.readdirSync(path.join(out, 'images')).length).toBe(first.reduce((n, scene) => n + 3 * (1 + scene.methods.length), 0));
  fs.rmSync(out, { recursive: true });
});

test('bench smoke: every figure measured, both sides decide and align alike, the report written', async ({ page }) => {
  test.setTimeout(300000);
  const r = await runBench(page, SMOKE_BENCH, () => {});
  const p = r.prefilter[0]!;
  for (const v of [p.oursMs, p.pmremMs, p.oursIblMs, r.replay.on.meanFrameMs, r.replay.off.meanFrameMs, r.rebuild.medianMs, r.rebuild.flatFillMedianMs, r.core.wasmNsPerFrame, r.core.nativeNsPerFrame, r.ecc.wasmMs, r.ecc.nativeMs]) {
    expect(Number.isFinite(v) && v > 0).toBe(true);
  }
  // Our prefilter against the brute-force reference at the sampled directions, on the
  // levels whose faces have at least 8 texels. 6%, not the IBL test's 3%: here the 4x4
  // directions per face fall between the texel centres of a 64-pixel cube's levels, so
  // bilinear reads add interpolation error next to the sun; a wrong face, orientation or
  // level would be off by tens of percent.
  const at = (r: number) => p.roughness.findIndex((x) => Math.abs(x - r) < 1e-9);
  for (const r of [0.2, 0.4, 0.6]) expect(p.oursError[at(r)]!, `ours at roughness ${r}`).toBeLessThan(0.06);
  // three.js's result is sampled in its own convention (x mirrored for a CubeTexture): a
  // wrong mirror or LOD mapping would show errors of tens of percent at the sharp levels.
  for (const r of [0.2, 0.4]) expect(p.pmremError[at(r)]!, `PMREM at roughness ${r}`).toBeLessThan(0.1);
  expect(r.replay.on.frames).toBe(60);
  expect(r.replay.off.frames).toBe(60);
  expect(r.replay.onSyncReadback.frames).toBe(60);
  expect(r.replay.onDriftOff.frames).toBe(60);
  expect(r.replay.onDriftOff.registered).toBe(0);
  for (const x of [r.replay.shadow.on, r.replay.shadow.off]) expect(x.frames).toBe(60);
  // The phone replays: the same frames without exposure times, solved from the pixels; the
  // main thread's core calls OpenCV only when the solves are put there (?solves=main).
  for (const x of [r.replay.phone, r.replay.phoneMainSolves]) expect(x.frames).toBe(60);
  expect(r.replay.phone.radiometrySolves).toBeGreaterThan(0);
  expect(r.replay.phone.mainThreadOpenCvCalls).toBe(0);
  expect(r.replay.phoneMainSolves.mainThreadOpenCvCalls).toBeGreaterThanOrEqual(r.replay.phoneMainSolves.radiometrySolves);
  expect(r.replay.phoneMainSolves.radiometrySolves).toBeGreaterThan(0);
  for (const x of [r.replay.on, r.replay.onSyncReadback]) expect(Object.values(x.longestCopyStepMs).every((v) => Number.isFinite(v) && v >= 0)).toBe(true);
  expect(r.rebuild.images).toBeGreaterThan(0);
  expect(r.core.keptWasm).toBe(r.core.keptNative); // the same C++ decides the same
  expect(r.ecc.warpDifferencePx).toBeLessThan(0.01);
  expect(r.download.coreWasm.raw).toBe(fs.statSync('web/generated/lumicap_core.wasm').size);
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'lumicap-bench-'));
  const { markdown } = writeBenchReport(out, r, SMOKE_BENCH, await machineInfo(page), 'npm run bench -- --smoke');
  expect(fs.readFileSync(markdown, 'utf8')).toContain('three.js PMREM');
  fs.rmSync(out, { recursive: true });
});

test('export smoke: npm run export\'s run on the demo session writes every lit probe in every format', async ({ page }) => {
  test.setTimeout(300000);
  await page.goto('/?autoplay=0&model=none&speed=max&keep=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const run = await runExport(page, path.resolve(import.meta.dirname, '..', 'build', 'web', 'data', 'sessions', 'demo.zip'), 'zip');
  expect(run.litProbes.length).toBeGreaterThan(0);
  const names = run.files.map((f) => f.name);
  expect(names[0]).toBe('lumicap-probes.zip');
  for (const p of run.litProbes) for (const ext of ['hdr', 'exr', 'ktx2', 'json']) expect(names).toContain(`probe-${p}.${ext}`);
  const index = JSON.parse(new TextDecoder().decode(run.files.find((f) => f.name === 'session.json')!.bytes));
  expect(index.probes.map((p: { probe: number }) => p.probe).sort()).toEqual([...run.litProbes].sort());
  const side = JSON.parse(new TextDecoder().decode(run.files.find((f) => f.name === `probe-${run.litProbes[0]}.json`)!.bytes));
  // The demo session carries exposure times: the units say so, and coverage is a fraction.
  expect(side.exposureScale).toBe('measured');
  expect(side.seenFraction).toBeGreaterThan(0);
  expect(side.seenFraction).toBeLessThanOrEqual(1);
  const hdr = run.files.find((f) => f.name === `probe-${run.litProbes[0]}.hdr`)!.bytes;
  expect(new TextDecoder().decode(hdr.subarray(0, 10))).toBe('#?RADIANCE');
});
