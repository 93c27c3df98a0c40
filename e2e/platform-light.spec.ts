// The platform's light estimate through a real capture session (live AR's path, with a
// synthetic session standing in for the camera): the platform's SH as the prior at the
// capture's scale, and its main light written into the built map where the camera did
// not look, left out where it did (capture/platformMainLight.ts).
import { expect, test } from '@playwright/test';
import { directionToTexel, texelDirection, texelSolidAngle } from '../web/src/common/cubeMath';
import { dot, normalize } from '../web/src/common/vec';
import { decodeFaces } from './helpers/cubeReadback';
import { openLab } from './helpers/lab';

const FACE = 64;
const SCENE = 'synthetic=kiara_1_dawn_1k.hdr&seed=3&duration=12&width=320&height=240&exposure=bracketed&encoding=png&poses=clean&trajectory=look-around';
/** The platform's SH: a constant radiance C (only its first term), so its capture scale is the data's weighted mean over C. */
const C = 0.5;
const INTENSITY = [4, 3, 2];

type Outcome = { kind: string; texels?: number[]; rgb?: number[]; irradiance?: number[]; coverage?: number };

test("the platform's main light goes into the built map where the camera has not looked, at the capture's scale, and not where it has", async ({ page }) => {
  test.setTimeout(600000);
  await openLab(page);
  const before = await page.evaluate(async ({ face, query, c }) => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    const ibl = new lab.IblProcessor(gpu);
    const source = await lab.syntheticSourceFromQuery(gpu, query);
    const pipeline = new lab.ProbePipeline(gpu, core, ibl, source.cameraResponse, { extractionReadFrames: 2, faceSize: face, driftCorrection: false });
    const engine = pipeline.capture;
    engine.setPlatformEstimate(Array.from({ length: 27 }, (_, i) => (i < 3 ? c / 0.282094791773878 : 0)));
    for (let i = 0; i < source.frameCount; i++) {
      const frame = await source.frame(i);
      pipeline.onFrame(frame, source.capabilities);
      lab.releaseFrame(frame);
      await engine.settleRadiometry();
    }
    await engine.settleRadiometry(true);
    engine.finishPendingWork();
    (window as unknown as { kept: unknown }).kept = { pipeline, ibl, source };
    return { faces: lab.readFaces(gl, engine.probeMaps(0)!.radiance!).map(lab.floatsToBase64), fill: engine.fillDescription };
  }, { face: FACE, query: SCENE, c: C });
  expect(before.fill).toContain("the platform's SH light estimate at the capture's scale");
  const map = decodeFaces(before.faces);

  // The least and the most seen of 400 directions (mean coverage within 5 degrees).
  const capCoverage = (d: number[]) => {
    let w = 0;
    let cov = 0;
    for (let f = 0; f < 6; f++) for (let j = 0; j < FACE; j++) for (let i = 0; i < FACE; i++) {
      if (dot(texelDirection(f, i, j, FACE), d) < Math.cos((5 * Math.PI) / 180)) continue;
      const o = texelSolidAngle(i, j, FACE);
      w += o;
      cov += o * map[f]![(j * FACE + i) * 4 + 3]!;
    }
    return cov / w;
  };
  const dirs = Array.from({ length: 400 }, (_, k) => {
    const y = 1 - (2 * k + 1) / 400;
    const r = Math.sqrt(1 - y * y);
    const phi = k * Math.PI * (3 - Math.sqrt(5));
    return normalize([r * Math.cos(phi), y, r * Math.sin(phi)]);
  }).map((d) => ({ d, coverage: capCoverage(d) }));
  dirs.sort((a, b) => a.coverage - b.coverage);
  const unseen = dirs[0]!;
  // Seen: the darkest well-covered direction (far from the dawn sun, which the capture may model itself).
  const at = (d: number[]) => {
    const { face, i, j } = directionToTexel(d, FACE);
    return map[face]![(j * FACE + i) * 4 + 1]!;
  };
  const seen = dirs.filter((x) => x.coverage >= 0.95).sort((a, b) => at(a.d) - at(b.d))[0]!;
  console.log(`unseen direction coverage ${unseen.coverage.toFixed(3)}, seen ${seen.coverage.toFixed(3)}`);
  expect(unseen.coverage).toBeLessThan(0.5);
  expect(seen.coverage).toBeGreaterThanOrEqual(0.5);

  const rebuildWith = (direction: number[]) =>
    page.evaluate(({ direction, intensity }) => {
      const { gl, blocks: lab } = window.lumicapLab!;
      const { pipeline } = (window as unknown as { kept: { pipeline: InstanceType<typeof lab.ProbePipeline> } }).kept;
      const engine = pipeline.capture;
      engine.setPlatformMainLight({ directionToLight: direction as [number, number, number], intensity: intensity as [number, number, number] });
      engine.buildNow(0);
      const o = engine.mainLightOutcome(0)!;
      const outcome = o.kind === 'added' ? { kind: o.kind, texels: Array.from(o.texels), rgb: Array.from(o.rgb), irradiance: o.irradiance } : { ...o };
      return { faces: lab.readFaces(gl, engine.probeMaps(0)!.radiance!).map(lab.floatsToBase64), outcome: outcome as Outcome, fill: engine.fillDescription };
    }, { direction, intensity: INTENSITY });

  // Unseen: added, written into the map, at k x I with k the capture's scale of the SH.
  const added = await rebuildWith(unseen.d);
  expect(added.outcome.kind).toBe('added');
  expect(added.fill).toContain("platform's main light: added where the camera has not looked");
  const after = decodeFaces(added.faces);
  const texels = added.outcome.texels!;
  texels.forEach((k, q) => {
    const f = Math.floor(k / (FACE * FACE));
    const t = k % (FACE * FACE);
    // What the map holds there is the patch (half floats: 1e-3), with coverage 0 (an estimate, not data).
    for (let ch = 0; ch < 3; ch++) expect(Math.abs(after[f]![t * 4 + ch]! / added.outcome.rgb![q * 3 + ch]! - 1)).toBeLessThan(1e-3);
    expect(after[f]![t * 4 + 3]).toBe(0);
  });
  // k independently: the weighted mean of the map over its fully covered texels, over C. The
  // GPU's fit also weighs partly covered texels by their coverage, which this leaves out: 5%.
  const sum = [0, 0, 0];
  let w = 0;
  for (let f = 0; f < 6; f++) for (let j = 0; j < FACE; j++) for (let i = 0; i < FACE; i++) {
    const t = (j * FACE + i) * 4;
    if (after[f]![t + 3]! < 1) continue;
    const o = texelSolidAngle(i, j, FACE);
    w += o;
    for (let ch = 0; ch < 3; ch++) sum[ch]! += o * after[f]![t + ch]!;
  }
  for (let ch = 0; ch < 3; ch++) {
    const k = sum[ch]! / w / C;
    const kUsed = added.outcome.irradiance![ch]! / INTENSITY[ch]!;
    console.log(`channel ${ch}: capture scale ${kUsed.toFixed(4)} used, ${k.toFixed(4)} from the covered texels`);
    expect(Math.abs(kUsed / k - 1), `channel ${ch} scale`).toBeLessThan(0.05);
  }

  // Seen: the data stands; nothing written at the direction.
  const kept = await rebuildWith(seen.d);
  expect(kept.outcome.kind).toBe('seen');
  const again = decodeFaces(kept.faces);
  const near = (f: number, i: number, j: number) => dot(texelDirection(f, i, j, FACE), seen.d) > Math.cos((1 * Math.PI) / 180);
  for (let f = 0; f < 6; f++) for (let j = 0; j < FACE; j++) for (let i = 0; i < FACE; i++) {
    if (!near(f, i, j)) continue;
    // Data there (coverage > 0), no disc of k I / omega (thousands of times the data) on top.
    expect(again[f]![(j * FACE + i) * 4 + 3]!).toBeGreaterThan(0);
    expect(again[f]![(j * FACE + i) * 4]!).toBeLessThan(100 * Math.max(map[f]![(j * FACE + i) * 4]!, 1e-3));
  }
  await page.evaluate(() => {
    const { pipeline, ibl, source } = (window as unknown as { kept: { pipeline: { dispose(): void }; ibl: { dispose(): void }; source: { dispose(): void } } }).kept;
    pipeline.dispose();
    ibl.dispose();
    source.dispose();
  });
});
