// GPU capture (thesis 4.3-4.5) in headless Chromium: HDR accumulation against the
// ground-truth cube of the same panorama, the SDR baseline, seams, the accumulation
// maths on constant frames, GPU vs core coverage, and the debug view.
import { expect, test } from '@playwright/test';
import { compareCubes, coveredFraction } from '../web/src/lab/cubeMetrics';
import { decodeFaces } from './helpers/cubeReadback';
import { openLab } from './helpers/lab';

const FACE = 64;
// A dawn sky with the sun low on the horizon (top 0.1% of texels ~45x the mean).
const SCENE = 'synthetic=kiara_1_dawn_1k.hdr&seed=3&duration=24&width=320&height=240&exposure=bracketed&encoding=png&poses=clean&trajectory=look-around';

/** The session through a capture (face size FACE), probe 0 built now; its map and the ground truth. */
async function capturedAndTruth(page: import('@playwright/test').Page, mode: 'hdr' | 'sdr', scene = SCENE, clippedSources: 'estimate' | 'off' = 'estimate') {
  await openLab(page);
  return page.evaluate(async ({ face, query, mode, clippedSources }) => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    const ibl = new lab.IblProcessor(gpu);
    const source = await lab.syntheticSourceFromQuery(gpu, query);
    // Clean poses: nothing for the drift correction to correct (its registrations would
    // only add their own 0.03-0.07 degrees; e2e/drift.spec.ts and the eval measure it).
    const pipeline = await lab.captureSource(gpu, core, ibl, source, { mode, faceSize: face, clippedSources, driftCorrection: false });
    const engine = pipeline.capture;
    engine.buildNow(0);
    const maps = engine.probeMaps(0)!;
    const truthCube = lab.createCubeTarget(gl, face, gl.RGBA32F, 'truth');
    const pass = new lab.EquirectToCubePass(gpu, source.panorama);
    const b64 = lab.floatsToBase64;
    // The truth at texel centres (what the projection measures) and over texels (the eval's).
    pass.run(truthCube, source.config.radianceScale, 'point');
    const truth = lab.readFaces(gl, truthCube).map(b64);
    pass.run(truthCube, source.config.radianceScale, 'area');
    const areaTruth = lab.readFaces(gl, truthCube).map(b64);
    const captured = lab.readFaces(gl, maps.radiance!).map(b64);
    pass.dispose();
    lab.disposeTarget(gl, truthCube);
    const info = engine.scheduler.probeInfo(0)!;
    const sources = (maps.clipped?.sources ?? []).map((x) => ({ direction: x.direction, modelled: x.modelled, energy: x.energy, measuredEnergy: x.measuredEnergy, note: x.note }));
    const result = { captured, truth, areaTruth, sources, coreSeen: info.seenSolidAngleFraction, readyCones: info.readyCones, builds: engine.completedBuilds.length, buildCosts: engine.completedBuilds.map((b) => `${b.images} images ${b.milliseconds.toFixed(0)} ms`) };
    pipeline.dispose();
    ibl.dispose();
    source.dispose();
    return result;
  }, { face: FACE, query: scene, mode, clippedSources });
}

test('HDR capture matches the ground-truth cube; the SDR baseline clips the sun', async ({ page }) => {
  test.setTimeout(600000);
  const hdr = await capturedAndTruth(page, 'hdr');
  const truth = decodeFaces(hdr.truth);
  const q = compareCubes(decodeFaces(hdr.captured), truth, FACE);
  console.log(`HDR: coverage ${q.coverage.toFixed(3)}, log RMSE ${q.logRmse.toFixed(4)} (scale ${q.scale.toExponential(3)}), peak ratio ${q.peakRatio.toFixed(3)} over ${q.peakTexels} texels; ready cones ${hdr.readyCones}, builds ${hdr.builds}`);
  console.log(`  builds (CPU submit time from start to extraction, spread over frames): ${hdr.buildCosts.join('; ')}`);
  // Against the area-integrated truth the same map errs more: the projection reads each
  // camera image at texel centres (as the thesis does), so a texel holds one point of the
  // scene, not its mean over the texel (logged; the eval's truth is the area mean).
  const area = compareCubes(decodeFaces(hdr.captured), decodeFaces(hdr.areaTruth), FACE);
  console.log(`  against the area-integrated truth: log RMSE ${area.logRmse.toFixed(4)}, peak ratio ${area.peakRatio.toFixed(3)}`);
  const anyData = compareCubes(decodeFaces(hdr.captured), truth, FACE, { minCoverage: 1e-9 });
  console.log(`  counting every texel with any data (${anyData.coverage.toFixed(3)} of the sphere): log RMSE ${anyData.logRmse.toFixed(4)}`);
  expect(q.coverage).toBeGreaterThan(0.3);
  // Acceptance bounds: log RMSE <= 0.10 over covered texels after the scale fit, and
  // the brightest 0.1% of the truth (the sun) recovered within a factor of 2.
  expect(q.logRmse).toBeLessThanOrEqual(0.1);
  expect(q.peakRatio).toBeGreaterThan(0.5);
  expect(q.peakRatio).toBeLessThan(2);
  // Coverage by the GPU (any data) against the core's 16x16-per-face estimate of the
  // kept images' footprint: both approximate the same union of frusta, on grids of
  // 64 and 16 texels per face; 0.03 of the sphere covers the coarse grid's border error.
  const gpuSeen = coveredFraction(decodeFaces(hdr.captured), FACE);
  console.log(`  seen: GPU ${gpuSeen.toFixed(4)}, core estimate ${hdr.coreSeen.toFixed(4)}`);
  expect(Math.abs(gpuSeen - hdr.coreSeen)).toBeLessThan(0.03);

  const sdr = await capturedAndTruth(page, 'sdr');
  const s = compareCubes(decodeFaces(sdr.captured), decodeFaces(sdr.truth), FACE);
  console.log(`SDR: coverage ${s.coverage.toFixed(3)}, log RMSE ${s.logRmse.toFixed(4)}, peak ratio ${s.peakRatio.toFixed(3)}`);
  // The SDR map cannot exceed the clip level of the frame that wrote a texel (1/t of
  // that frame, in radiance x radianceScale units): at the sun it stays far below the truth.
  expect(s.peakRatio).toBeLessThan(0.5 * q.peakRatio);
  expect(s.peakRatio).toBeLessThan(0.5);
});

test('a clipped midday sun is estimated from its surround: closer to the truth than its clip level, in the right direction', async ({ page }) => {
  test.setTimeout(600000);
  // rooitou_park: a sun 65% of the sphere's energy within 1 degree, clipped at every exposure.
  const scene = 'synthetic=rooitou_park_1k.hdr&seed=5&duration=24&width=320&height=240&exposure=bracketed&encoding=png&poses=clean&trajectory=look-around';
  const on = await capturedAndTruth(page, 'hdr', scene, 'estimate');
  const off = await capturedAndTruth(page, 'hdr', scene, 'off');
  // The eval's truth (area means): the sun's energy is what lighting sees.
  const truth = decodeFaces(on.areaTruth);
  const qOn = compareCubes(decodeFaces(on.captured), truth, FACE);
  const qOff = compareCubes(decodeFaces(off.captured), truth, FACE, { scale: qOn.scale });
  console.log(`peak ratio (top 0.1%): estimate ${qOn.peakRatio.toFixed(3)}, clip level ${qOff.peakRatio.toFixed(3)}; sources ${JSON.stringify(on.sources.map((x) => [x.modelled, x.note]))}`);
  // The truth's brightest texel.
  let best = -1;
  let sun: number[] = [0, 1, 0];
  const { texelDirection } = await import('../web/src/common/cubeMath');
  truth.forEach((face, f) => {
    for (let t = 0; t < FACE * FACE; t++) {
      const l = 0.2126 * face[t * 4]! + 0.7152 * face[t * 4 + 1]! + 0.0722 * face[t * 4 + 2]!;
      if (l > best) (best = l), (sun = texelDirection(f, t % FACE, Math.floor(t / FACE), FACE));
    }
  });
  const modelled = on.sources.filter((x) => x.modelled);
  expect(modelled.length).toBeGreaterThan(0);
  const main = modelled.sort((a, b) => b.energy[1]! - a.energy[1]!)[0]!;
  const angle = (Math.acos(Math.min(1, main.direction[0]! * sun[0]! + main.direction[1]! * sun[1]! + main.direction[2]! * sun[2]!)) * 180) / Math.PI;
  console.log(`main source ${angle.toFixed(2)} deg from the truth's brightest texel (a texel: 1.4 deg), energy x${(main.energy[1]! / main.measuredEnergy[1]!).toFixed(1)} the clip level's`);
  // Within two texels of the truth's brightest texel (the issue asks 2 degrees at face 128).
  expect(angle).toBeLessThan(2.8);
  // The clip level holds a few percent of the sun (measured 0.033); the estimate 1.18 of
  // the truth here, bounded within -40%..+80% (the eval at face 128 measures 1.09; at
  // face 64 the surround fitted reaches 3.6 degrees out, where real aureoles decay slower
  // than Buie's and the disc comes out brighter).
  expect(qOff.peakRatio).toBeLessThan(0.2);
  expect(qOn.peakRatio).toBeGreaterThan(0.6);
  expect(qOn.peakRatio).toBeLessThan(1.8);
});

test('accumulation maths: constant frames at known exposures give the exact radiance', async ({ page }) => {
  await openLab(page);
  const result = await page.evaluate(() => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    const code = [100, 150, 200];
    const exposures = [1 / 100, 1 / 50, 1 / 25];
    const run = (options: Record<string, unknown>) => {
      const ibl = new lab.IblProcessor(gpu);
      const engine = new lab.ProbePipeline(gpu, core, ibl, { kind: 'named', name: 'srgb' }, { faceSize: 32, scheduler: { minIntervalSeconds: 0 }, ...options });
      const w = 64;
      const h = 48;
      const pixels = new Uint8Array(w * h * 4);
      for (let i = 0; i < w * h; i++) pixels.set([code[0]!, code[1]!, code[2]!, 255], i * 4);
      exposures.forEach((t, i) => {
        const d = engine.onFrame(
          { index: i, timestampSeconds: i * 0.1, worldFromCamera: { position: [0, 1.5, 0], orientation: [0, 0, 0, 1] }, intrinsics: { fx: 40, fy: 40, cx: 32, cy: 24, width: w, height: h }, exposure: { seconds: t, iso: 100, source: 'metadata' }, image: { width: w, height: h, pixels } },
          { canSetExposure: false, knowsResponse: true },
        );
        if (!d.keep) throw new Error(`frame ${i} was not kept`);
      });
      engine.capture.buildNow(0);
      const maps = engine.capture.probeMaps(0)!;
      const faces = [0, 1, 2, 3, 4, 5].map((f) => Array.from(lab.readFace(gl, maps.radiance!, f)));
      // IBL after the build: the map is uniform (covered texels and ambient alike), so its
      // SH9 irradiance is pi L and every prefiltered level is L.
      const lighting = engine.lightingOf(0)!;
      const sh9 = ibl.readSh9(lighting);
      const rough = Array.from(lab.readCubeLevel(gl, lighting.specular, 0, 3, 4));
      engine.dispose();
      ibl.dispose();
      return { faces, sh9, rough };
    };
    return { ours: run({}), thesis: run({ falloffInWeights: false, perChannelWeights: false, distrustClipped: false, coverageGain: 1 }), inverse: code.map((c) => lab.inverseResponseTable('srgb')[c]!) };
  });
  // Exact values (constant y: every image has the same weight w_c at a texel):
  //   per channel (ours):   L_c = x_c sum(t) / sum(t^2)
  //   channel mean (thesis): L_c = x_c (w_c / mean w) sum(t) / sum(t^2)
  const t = [1 / 100, 1 / 50, 1 / 25];
  const ratio = t.reduce((a, b) => a + b, 0) / t.reduce((a, b) => a + b * b, 0);
  const w = [100, 150, 200].map((c) => Math.exp((-4 * (c / 255 - 0.5) ** 2) / 0.25));
  const meanW = (w[0]! + w[1]! + w[2]!) / 3;
  for (const [name, faces, expected] of [
    ['ours', result.ours.faces, result.inverse.map((x) => x * ratio)],
    ['thesis', result.thesis.faces, result.inverse.map((x, c) => ((x * w[c]!) / meanW) * ratio)],
  ] as const) {
    let covered = 0;
    for (const face of faces) {
      for (let k = 0; k < face.length; k += 4) {
        if (face[k + 3]! <= 0) continue;
        covered++;
        // Half-float output: relative precision 2^-11 (4.9e-4); 1e-3 allows the rounding of
        // the float32 sums too. Texels blended with ambient hold the same value (the
        // ambient is the mean of identical texels), so every covered texel must match.
        for (let c = 0; c < 3; c++) expect(Math.abs(face[k + c]! / expected[c]! - 1), `${name} channel ${c}`).toBeLessThan(1e-3);
      }
    }
    expect(covered, `${name}: texels covered`).toBeGreaterThan(200);
  }
  // The IBL processing that follows every build, on this uniform map (half-float input:
  // 1e-3 relative).
  const L = result.inverse.map((x) => x * ratio);
  const { sh9Irradiance } = await import('../web/src/ibl/sh9');
  for (const n of [[0, 1, 0], [1, 0, 0], [0, 0, -1]]) sh9Irradiance(result.ours.sh9, n).forEach((e, c) => expect(Math.abs(e / (Math.PI * L[c]!) - 1)).toBeLessThan(1e-3));
  for (let k = 0; k < result.ours.rough.length; k += 4) for (let c = 0; c < 3; c++) expect(Math.abs(result.ours.rough[k + c]! / L[c]! - 1)).toBeLessThan(1e-3);
});

test('texels clipped in every image are marked per channel; an extended clipped region keeps its lower bound', async ({ page }) => {
  await openLab(page);
  const result = await page.evaluate(() => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    const w = 64;
    const h = 48;
    // Three frames from one pose: the left half clips blue in all three and red in the
    // first two only (frame 3 sees red at 200); the right half never clips.
    const frame = (left: [number, number, number]) => {
      const pixels = new Uint8Array(w * h * 4);
      for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) pixels.set(x < w / 2 ? [...left, 255] : [100, 100, 100, 255], (y * w + x) * 4);
      return pixels;
    };
    const frames = [frame([255, 150, 255]), frame([255, 150, 255]), frame([200, 150, 255])];
    const run = (clippedSources: 'estimate' | 'off') => {
      const ibl = new lab.IblProcessor(gpu);
      const engine = new lab.ProbePipeline(gpu, core, ibl, { kind: 'named', name: 'srgb' }, { faceSize: 32, scheduler: { minIntervalSeconds: 0 }, clippedSources });
      frames.forEach((pixels, i) => {
        const d = engine.onFrame(
          { index: i, timestampSeconds: i * 0.1, worldFromCamera: { position: [0, 1.5, 0], orientation: [0, 0, 0, 1] }, intrinsics: { fx: 40, fy: 40, cx: 32, cy: 24, width: w, height: h }, exposure: { seconds: [1 / 100, 1 / 50, 1 / 25][i]!, iso: 100, source: 'metadata' }, image: { width: w, height: h, pixels } },
          { canSetExposure: false, knowsResponse: true },
        );
        if (!d.keep) throw new Error(`frame ${i} was not kept`);
      });
      engine.capture.buildNow(0);
      const maps = engine.capture.probeMaps(0)!;
      const faces = [0, 1, 2, 3, 4, 5].map((f) => Array.from(lab.readFace(gl, maps.radiance!, f)));
      const clipped = maps.clipped!;
      const out = { faces, flags: Array.from(clipped.flags), clippedTexels: clipped.clippedTexels, sources: clipped.sources.map((x) => ({ modelled: x.modelled, radius: x.equivalentRadiusDegrees, note: x.note })) };
      engine.dispose();
      ibl.dispose();
      return out;
    };
    return { estimate: run('estimate'), off: run('off') };
  });
  const counts = [0, 0, 0, 0, 0, 0, 0, 0];
  for (const f of result.estimate.flags) counts[f]!++;
  console.log(`flags by value (bit 0 red, 1 green, 2 blue): ${counts.join(' ')}; sources ${JSON.stringify(result.estimate.sources)}`);
  // Only blue is clipped in every image; red was seen unclipped in frame 3, green never clipped.
  expect(counts[4]).toBeGreaterThan(100);
  expect(counts[4]).toBe(result.estimate.clippedTexels);
  // The left half of a 64-degree view is one region far larger than a sun: its clip level stays.
  expect(result.estimate.sources).toHaveLength(1);
  expect(result.estimate.sources[0]!.modelled).toBe(false);
  expect(result.estimate.faces).toEqual(result.off.faces);
});

test('an image spanning a cube corner lands without seams across face borders', async ({ page }) => {
  await openLab(page);
  const faces64 = await page.evaluate(async () => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    const pano = lab.decodeHdr(new Uint8Array(await (await fetch('data/hdri/lebombo_1k.hdr')).arrayBuffer()));
    const config = { ...lab.DEFAULT_SYNTHETIC, width: 320, height: 240, noise: true, response: 'lumicap-s-curve' as const };
    const camera = new lab.SyntheticCameraPass(gpu, pano, config.width, config.height);
    // Looking at the (+X, +Y, -Z) corner: the image covers three faces and their shared corner.
    const d = [1 / Math.sqrt(3), 1 / Math.sqrt(3), -1 / Math.sqrt(3)];
    const axis = [d[1]!, -d[0]!, 0];
    const s = Math.hypot(...axis);
    const half = Math.acos(-d[2]!) / 2;
    const q: [number, number, number, number] = [(axis[0]! / s) * Math.sin(half), (axis[1]! / s) * Math.sin(half), 0, Math.cos(half)];
    const pose = { position: [0, 1.5, 0] as [number, number, number], orientation: q };
    const planned = { index: 0, timestampSeconds: 0, truePose: pose, reportedPose: pose, exposureSeconds: 1 / 500, exposureSource: 'metadata' as const, iso: 100 };
    const pixels = camera.render(planned, { intrinsics: lab.intrinsicsOf(config), response: config.response, radianceScale: 100, noise: true, seed: 1 }).slice();
    const ibl = new lab.IblProcessor(gpu);
    const engine = new lab.ProbePipeline(gpu, core, ibl, { kind: 'named', name: 'lumicap-s-curve' }, { faceSize: 64 });
    engine.onFrame({ index: 0, timestampSeconds: 0, worldFromCamera: pose, intrinsics: lab.intrinsicsOf(config), exposure: { seconds: 1 / 500, iso: 100, source: 'metadata' }, image: { width: 320, height: 240, pixels } }, { canSetExposure: false, knowsResponse: true });
    engine.capture.buildNow(0);
    const faces = [0, 1, 2, 3, 4, 5].map((f) => Array.from(lab.readFace(gl, engine.capture.probeMaps(0)!.radiance!, f)));
    engine.dispose();
    ibl.dispose();
    camera.dispose();
    return faces;
  });
  const { directionToTexel, cubeFaceDirection } = await import('../web/src/common/cubeMath');
  const { normalize } = await import('../web/src/common/vec');
  const n = 64;
  const lum = (f: number, i: number, j: number) => {
    const k = (j * n + i) * 4;
    const v = faces64[f]!;
    return v[k + 3]! >= 0.99 ? Math.log(0.2126 * v[k]! + 0.7152 * v[k + 1]! + 0.0722 * v[k + 2]!) : Number.NaN;
  };
  // Pairs of neighbouring texels: across a face border (the texel just beyond the
  // edge, found by direction) and inside faces (the next texel in the row).
  const across: number[] = [];
  const mirrored: number[] = []; // control: the wrong neighbour across the border
  const inside: number[] = [];
  for (let f = 0; f < 6; f++) {
    for (let j = 0; j < n; j++) {
      for (let i = 0; i < n; i++) {
        const a = lum(f, i, j);
        if (Number.isNaN(a)) continue;
        if (i + 1 < n && !Number.isNaN(lum(f, i + 1, j))) inside.push(Math.abs(a - lum(f, i + 1, j)));
        // Each border texel and its neighbour one texel beyond each edge it touches.
        const sc = (2 * i + 1) / n - 1;
        const tc = (2 * j + 1) / n - 1;
        const outward: Array<[number, number]> = [];
        if (i === 0) outward.push([-1 - 1 / n, tc]);
        if (i === n - 1) outward.push([1 + 1 / n, tc]);
        if (j === 0) outward.push([sc, -1 - 1 / n]);
        if (j === n - 1) outward.push([sc, 1 + 1 / n]);
        for (const [s, t] of outward) {
          const beyond = directionToTexel(normalize(cubeFaceDirection(f, s, t)), n);
          if (beyond.face === f) continue;
          const b = lum(beyond.face, beyond.i, beyond.j);
          if (!Number.isNaN(b)) across.push(Math.abs(a - b));
          const m = lum(beyond.face, n - 1 - beyond.i, n - 1 - beyond.j);
          if (!Number.isNaN(m)) mirrored.push(Math.abs(a - m));
        }
      }
    }
  }
  const mean = (v: number[]) => v.reduce((x, y) => x + y, 0) / v.length;
  console.log(`seams: ${across.length} pairs across borders, mean |d log L| ${mean(across).toFixed(4)}; ${inside.length} inside, ${mean(inside).toFixed(4)}`);
  expect(across.length).toBeGreaterThan(60); // the image reaches three borders
  // Across the border, neighbours are as alike as neighbours inside a face (noise and
  // texture); a gap or a misplaced face would make them 10x larger. 1.5x is the bound.
  expect(mean(across)).toBeLessThan(1.5 * mean(inside));
  // The check can fail: pairing each border texel with a mirrored (wrong) neighbour
  // gives differences far above the interior's.
  if (mirrored.length > 0) expect(mean(mirrored)).toBeGreaterThan(2 * mean(inside));
});

test('the debug view shows the six faces of a probe in a cross', async ({ page }) => {
  await openLab(page);
  const cells = await page.evaluate(async () => {
    const { gl, gpu, blocks: lab } = window.lumicapLab!;
    const pano = lab.decodeHdr(new Uint8Array(await (await fetch('data/hdri/lebombo_1k.hdr')).arrayBuffer()));
    const cube = lab.createCubeTarget(gl, 64, gl.RGBA16F, 'view test');
    const pass = new lab.EquirectToCubePass(gpu, pano);
    pass.run(cube);
    const preview = new lab.CubePreviewPass(gpu);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight);
    gl.clearColor(0, 0, 0, 1);
    gl.clear(gl.COLOR_BUFFER_BIT);
    preview.draw(cube.texture, [0, 0, 640, 480], 0.25);
    // Mean colour of each of the 12 cells of the 4 x 3 grid (rows from the top).
    const px = new Uint8Array(640 * 480 * 4);
    gl.readPixels(0, 0, 640, 480, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const means: number[][] = [];
    for (let row = 0; row < 3; row++) {
      for (let col = 0; col < 4; col++) {
        let sum = 0;
        let n = 0;
        for (let y = 480 - (row + 1) * 160 + 10; y < 480 - row * 160 - 10; y++) for (let x = col * 160 + 10; x < (col + 1) * 160 - 10; x++) (sum += px[(y * 640 + x) * 4]! + px[(y * 640 + x) * 4 + 1]! + px[(y * 640 + x) * 4 + 2]!), n++;
        means.push([row, col, sum / n / 3]);
      }
    }
    pass.dispose();
    preview.dispose();
    lab.disposeTarget(gl, cube);
    return means;
  });
  // The cross: +Y above, -X +Z +X -Z across the middle, -Y below; the other six cells
  // are the background (0.08, 0.08, 0.09: codes 20, 20, 23, mean 21).
  const faceCells = new Set(['0,1', '1,0', '1,1', '1,2', '1,3', '2,1']);
  for (const [row, col, mean] of cells) {
    if (faceCells.has(`${row},${col}`)) expect(Math.abs(mean! - 21), `cell ${row},${col} shows a face`).toBeGreaterThan(5);
    else expect(mean!).toBeCloseTo(21, 0);
  }
  // Screenshot against the committed reference. Tolerance: 1% of pixels may differ (by
  // any amount) and colours by 0.1 (Playwright's YIQ threshold): SwiftShader is
  // deterministic on one machine, but other Chromium builds round texture filtering
  // slightly differently.
  await expect(page.locator('#lab')).toHaveScreenshot('cube-cross.png', { maxDiffPixelRatio: 0.01, threshold: 0.1 });
});

test('over the memory budget, the least recently used probe drops its images but keeps its map', async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(() => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    const w = 64;
    const h = 48;
    const imageBytes = w * h * 4;
    const ibl = new lab.IblProcessor(gpu);
    const pipeline = new lab.ProbePipeline(gpu, core, ibl, null, { faceSize: 32, memoryBudgetBytes: Number.MAX_SAFE_INTEGER, scheduler: { minIntervalSeconds: 0 } });
    const engine = pipeline.capture;
    let mapBytes = 0;
    const pixels = new Uint8Array(w * h * 4).fill(128);
    let index = 0;
    const visit = (x: number) => {
      for (const t of [1 / 100, 1 / 50, 1 / 25]) {
        engine.onFrame(
          { index, timestampSeconds: index * 0.1, worldFromCamera: { position: [x, 1.5, 0], orientation: [0, 0, 0, 1] }, intrinsics: { fx: 40, fy: 40, cx: 32, cy: 24, width: w, height: h }, exposure: { seconds: t, iso: 100, source: 'metadata' }, image: { width: w, height: h, pixels } },
          { canSetExposure: false, knowsResponse: false },
        );
        index++;
      }
    };
    const snapshots = [];
    for (const [probe, x] of [[0, 0], [1, 2], [2, 4]] as const) {
      visit(x);
      engine.buildNow(probe);
      if (probe === 0) {
        // One probe's maps (radiance with mips, specular cube, SH9): room for three, and the images of two.
        mapBytes = engine.memoryBytes().maps;
        engine.options.memoryBudgetBytes = 3 * mapBytes + 6 * imageBytes;
      }
      snapshots.push([0, 1, 2].map((p) => ({ images: engine.imageBytes(p), map: engine.probeMaps(p)?.radiance ? 1 : 0 })));
    }
    const memory = engine.memoryBytes();
    const total = memory.images + memory.maps;
    const budget = engine.options.memoryBudgetBytes;
    pipeline.dispose();
    ibl.dispose();
    return { snapshots, total, budget, imageBytes };
  });
  const last = r.snapshots[2]!;
  expect(last[0]).toEqual({ images: 0, map: 1 }); // least recently used: images dropped, map kept
  expect(last[1]!.images).toBe(3 * r.imageBytes);
  expect(last[2]!.images).toBe(3 * r.imageBytes);
  expect(r.total).toBeLessThanOrEqual(r.budget);
  expect(r.snapshots[1]![0]!.images).toBe(3 * r.imageBytes); // before the third probe, all fit
});

test("the session's end rebuilds a built probe with images kept since its build, and only such a probe", async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(() => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    const w = 64;
    const h = 48;
    const ibl = new lab.IblProcessor(gpu);
    // A rebuild would need 54 new ready cones: between the first build and the end, the scheduler asks for none.
    const pipeline = new lab.ProbePipeline(gpu, core, ibl, null, { faceSize: 32, memoryBudgetBytes: Number.MAX_SAFE_INTEGER, scheduler: { minIntervalSeconds: 0, firstBuildReadyCones: 1, rebuildNewReadyCones: 54 } });
    const engine = pipeline.capture;
    let index = 0;
    // Three exposures of one view (fills one cone): yaw in radians about +Y, grey level.
    const look = (yaw: number, grey: number) => {
      const pixels = new Uint8Array(w * h * 4).fill(grey);
      for (const t of [1 / 100, 1 / 50, 1 / 25]) {
        engine.onFrame(
          { index, timestampSeconds: index * 0.1, worldFromCamera: { position: [0, 1.5, 0], orientation: [0, Math.sin(yaw / 2), 0, Math.cos(yaw / 2)] }, intrinsics: { fx: 40, fy: 40, cx: 32, cy: 24, width: w, height: h }, exposure: { seconds: t, iso: 100, source: 'metadata' }, image: { width: w, height: h, pixels } },
          { canSetExposure: false, knowsResponse: false },
        );
        index++;
      }
    };
    const state = () => {
      const faces = lab.readFaces(gl, engine.probeMaps(0)!.radiance!);
      let covered = 0;
      for (const f of faces) for (let k = 3; k < f.length; k += 4) covered += f[k]! >= 0.5 ? 1 : 0;
      const centre = (16 * 32 + 16) * 4;
      return { builds: engine.probeMaps(0)!.builds, covered, front: faces[5]![centre + 1]!, back: faces[4]![centre + 1]!, backCovered: faces[4]![centre + 3]! };
    };
    look(0, 100); // down -Z
    engine.finishPendingWork();
    const first = state();
    engine.finishPendingWork(); // nothing kept since: no rebuild
    const again = state();
    look(Math.PI, 200); // down +Z, a brighter wall: kept, but no rebuild is due
    for (let k = 0; k < 5; k++) engine.advanceBuild();
    const beforeEnd = { ...state(), needsBuild: engine.scheduler.probeInfo(0)!.needsBuild };
    engine.finishPendingWork();
    const end = state();
    engine.finishPendingWork();
    const endAgain = state();
    pipeline.dispose();
    ibl.dispose();
    return { first, again, beforeEnd, end, endAgain };
  });
  expect(r.first.builds).toBe(1);
  expect(r.again.builds, 'no image kept since the build: not rebuilt').toBe(1);
  expect(r.beforeEnd.needsBuild, 'the scheduler asks for no rebuild').toBe(false);
  expect(r.beforeEnd.builds).toBe(1);
  expect(r.beforeEnd.backCovered, 'the new view is not in the map before the end').toBeLessThan(0.5);
  expect(r.end.builds, 'the end rebuilds it').toBe(2);
  expect(r.end.covered, 'the new view is in the map').toBeGreaterThan(1.5 * r.first.covered);
  expect(r.end.backCovered).toBe(1);
  expect(r.end.back, 'the brighter wall, where it was seen').toBeGreaterThan(1.5 * r.end.front);
  expect(r.endAgain.builds, 'a second end: nothing new').toBe(2);
});
