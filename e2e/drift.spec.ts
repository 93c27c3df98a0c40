// The pose-drift correction (issue #16; capture/driftCorrection.ts) on the GPU and in its
// worker, against what is known: a synthetic camera frame (its true orientation known)
// stored with a reported orientation off by a known rotation and registered to the
// ground-truth map of the same panorama; a textureless view refused; a worker that
// crashes leaving the capture running with a message, and the next session working.
// The eval measures the correction over whole sessions (npm run eval: orientation table).
import { expect, test } from '@playwright/test';
import { openLab } from './helpers/lab';

test.describe.configure({ timeout: 240_000 });

test('a kept image registered to the true map recovers a known 0.3-2.5 degree offset of its reported orientation', async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(async () => {
    const { gl, gpu, blocks: lab } = window.lumicapLab!;
    const config = { ...lab.DEFAULT_SYNTHETIC, panoramaName: 'lebombo_1k.hdr', seed: 21, durationSeconds: 4, fps: 10, width: 320, height: 240, exposure: 'auto' as const, noise: true, encoding: 'png' as const, poseError: lab.CLEAN_POSES };
    const source = await lab.SyntheticSource.create(gpu, config, 'look-around');
    const cube = lab.createCubeTarget(gl, 128, gl.RGBA16F, 'truth');
    const toCube = new lab.EquirectToCubePass(gpu, source.panorama);
    toCube.run(cube, config.radianceScale);
    toCube.dispose();
    const inverse = lab.createInverseResponseTexture(gl, source.cameraResponse);
    const store = new lab.ImageStore(gl, 320);
    const worker = new lab.CoreWorker();
    // The true map as a version whose images are six error-free 100-degree views at t = 0
    // (the six cube directions): a registration to it measures the image's offset itself.
    const views = [[[0, 1, 0], 0], [[0, 1, 0], 90], [[0, 1, 0], 180], [[0, 1, 0], 270], [[1, 0, 0], 90], [[1, 0, 0], -90]] as const;
    const truthImages = views.map(([axis, degrees], i) => {
      const q = lab.quatFromAxisAngle(axis, (degrees * Math.PI) / 180);
      return { imageId: -1 - i, timestampSeconds: 0, builtOrientation: q, worldFromCamera: { position: [0, 0, 0] as [number, number, number], orientation: q }, reportedOrientation: q, intrinsics: { fx: 50, fy: 50, cx: 60, cy: 60, width: 120, height: 120 }, exposureSeconds: 1, distanceMetres: 0 };
    });
    // One correction per case: the offsets are arbitrary, not a drift the filter should believe in.
    const correction = () => {
      const d = new lab.DriftCorrection(gpu, worker);
      return { drift: d, version: d.newMapVersion(0, 0, truthImages) };
    };
    const cases: Array<{ offsetDegrees: number; errorDegrees: number; registration: string }> = [];
    const axes = [[0, 1, 0], [1, 0, 0], [0.6, 0.64, 0.48], [0, 0, 1], [-0.48, 0.6, 0.64]];
    const offsets = [0.3, 0.8, 1.5, 2.5, 2.0];
    for (let k = 0; k < offsets.length; k++) {
      const frame = await source.frame(5 + 7 * k);
      const truth = frame.groundTruth!.worldFromCamera.orientation;
      const offset = lab.quatFromAxisAngle(axes[k]!, (offsets[k]! * Math.PI) / 180);
      const reported = lab.quatMultiply(truth, offset); // camera frame: true = reported * offset^-1
      const img = store.store({ ...frame, worldFromCamera: { position: frame.worldFromCamera.position, orientation: reported } }, frame.index, 0, 0);
      const { drift, version } = correction();
      drift.request(img, cube, version, inverse);
      await drift.settle((id) => store.get(id), () => []);
      const expected = lab.quatToRotationVector(lab.quatMultiply(truth, lab.quatConjugate(reported)));
      const answer = drift.trace.at(-1);
      const z = answer?.kind === 'registration' && answer.measured ? answer.measured : ([Number.NaN, Number.NaN, Number.NaN] as const);
      drift.dispose();
      cases.push({ offsetDegrees: offsets[k]!, errorDegrees: (Math.hypot(z[0]! - expected[0], z[1]! - expected[1], z[2]! - expected[2]) * 180) / Math.PI, registration: img.registration });
    }
    // A textureless view (a flat wall against a flat map) is refused, not trusted.
    lab.uploadCubeFaces(gl, cube, Array.from({ length: 6 }, () => new Float32Array(128 * 128 * 4).fill(1)));
    const flat = await source.frame(0);
    const flatImg = store.store({ ...flat, image: { width: flat.image.width, height: flat.image.height, pixels: new Uint8Array(flat.image.width * flat.image.height * 4).fill(128) } }, 999, 0, 0);
    const { drift, version } = correction();
    drift.request(flatImg, cube, version, inverse);
    await drift.settle((id) => store.get(id), () => []);
    const flatResult = { registration: flatImg.registration, reason: drift.stats.lastRefusal };
    worker.dispose();
    drift.dispose();
    store.dispose();
    source.dispose();
    return { cases, flatResult };
  });
  console.log(`registration of a synthetic frame to the true map: ${r.cases.map((c) => `${c.offsetDegrees} deg -> error ${c.errorDegrees.toFixed(3)} deg`).join(', ')}`);
  // The native test holds the registration itself to the issue's 0.05 degrees on an exact
  // field; here the map is a 128-px cube (0.7 degrees per texel, area-integrated) of the
  // panorama and the camera the synthetic one (bilinear from the full panorama, noise,
  // 8 bits), which differ in their own right: measured 0.028-0.075 degrees. Bound 0.1.
  for (const c of r.cases) {
    expect(c.registration, `${c.offsetDegrees} deg`).toBe('registered');
    expect(c.errorDegrees, `${c.offsetDegrees} deg`).toBeLessThan(0.1);
  }
  expect(r.flatResult.registration).toBe('refused');
  expect(r.flatResult.reason).toContain('texture');
});

test("a crashed worker leaves the capture running uncorrected with a message; the next session's worker registers again", async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(async () => {
    const { gpu, core, blocks: lab } = window.lumicapLab!;
    const config = { ...lab.DEFAULT_SYNTHETIC, panoramaName: 'lebombo_1k.hdr', seed: 22, durationSeconds: 12, fps: 10, width: 320, height: 240, exposure: 'bracketed' as const, noise: true, encoding: 'png' as const, poseError: lab.REALISTIC_POSES };
    const source = await lab.SyntheticSource.create(gpu, config, 'look-around');
    const ibl = new lab.IblProcessor(gpu);
    const run = async (crashAtFrame: number) => {
      const pipeline = new lab.ProbePipeline(gpu, core, ibl, source.cameraResponse, { faceSize: 32 });
      const capture = pipeline.capture;
      let crashMessage = '';
      let registeredAtCrash = 0;
      for (let i = 0; i < source.frameCount; i++) {
        if (i === crashAtFrame) {
          registeredAtCrash = capture.driftState!.registered;
          crashMessage = String(await capture.crashDriftWorkerForTest());
        }
        const frame = await source.frame(i);
        capture.onFrame(frame, source.capabilities);
        await capture.settleDrift();
      }
      capture.finishPendingWork();
      const state = capture.driftState!;
      const out = { builds: capture.completedBuilds.length, registered: state.registered, registeredAtCrash, workerFailure: state.workerFailure, crashMessage, kept: capture.keptOrientations().length };
      pipeline.dispose();
      return out;
    };
    const crashed = await run(70);
    const next = await run(Number.MAX_SAFE_INTEGER);
    ibl.dispose();
    source.dispose();
    return { crashed, next };
  });
  console.log(`worker crash: ${JSON.stringify(r)}`);
  expect(r.crashed.registeredAtCrash, 'registrations before the crash').toBeGreaterThan(0);
  expect(r.crashed.crashMessage).toContain('failed');
  expect(r.crashed.workerFailure).toContain("the core's worker failed");
  expect(r.crashed.registered, 'no registration after the crash').toBe(r.crashed.registeredAtCrash);
  expect(r.crashed.builds, 'the capture carried on').toBeGreaterThan(1);
  expect(r.next.workerFailure).toBeNull();
  expect(r.next.registered, "the next session's new worker registers").toBeGreaterThan(r.crashed.registeredAtCrash);
});

test("a crashed worker moves a phone's radiometry solves to the main thread with a message; capture goes on and the next session solves in its worker", async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(async () => {
    const { gpu, core, blocks: lab } = window.lumicapLab!;
    const config = { ...lab.DEFAULT_SYNTHETIC, panoramaName: 'lebombo_1k.hdr', seed: 23, durationSeconds: 12, fps: 10, width: 320, height: 240, exposure: 'auto' as const, noise: true, encoding: 'png' as const, poseError: lab.REALISTIC_POSES };
    const source = await lab.SyntheticSource.create(gpu, config, 'look-around');
    const ibl = new lab.IblProcessor(gpu);
    // A phone: no exposure times and no response (the eval's phone frames).
    const phone = { canSetExposure: false, knowsResponse: false };
    const run = async (crashAtFrame: number) => {
      const pipeline = new lab.ProbePipeline(gpu, core, ibl, null, { faceSize: 32 });
      const capture = pipeline.capture;
      let solvesAtCrash = 0;
      let crashMessage = '';
      for (let i = 0; i < source.frameCount; i++) {
        if (i === crashAtFrame) {
          solvesAtCrash = capture.radiometryState?.solves ?? 0;
          crashMessage = String(await capture.crashDriftWorkerForTest());
        }
        const frame = await source.frame(i);
        capture.onFrame({ ...frame, exposure: { seconds: 0, iso: 0, source: 'unknown' } }, phone);
        await capture.settleDrift();
        await capture.settleRadiometry();
      }
      capture.finishPendingWork();
      const s = capture.radiometryState!;
      const out = { builds: capture.completedBuilds.length, solves: s.solves, solvesAtCrash, solvesOn: s.solvesOn, workerFailure: s.workerFailure, crashMessage };
      pipeline.dispose();
      return out;
    };
    const crashed = await run(60);
    const next = await run(Number.MAX_SAFE_INTEGER);
    ibl.dispose();
    source.dispose();
    return { crashed, next };
  });
  console.log(`worker crash, phone radiometry: ${JSON.stringify(r)}`);
  expect(r.crashed.solvesAtCrash, 'solves in the worker before the crash').toBeGreaterThan(0);
  expect(r.crashed.crashMessage).toContain('failed');
  expect(r.crashed.solvesOn).toBe('main');
  expect(r.crashed.workerFailure).toContain("the core's worker failed");
  expect(r.crashed.solves, 'solves after the crash, on the main thread').toBeGreaterThan(r.crashed.solvesAtCrash);
  expect(r.crashed.builds, 'the capture carried on').toBeGreaterThan(1);
  expect(r.next.solvesOn).toBe('worker');
  expect(r.next.workerFailure).toBeNull();
  expect(r.next.solves).toBeGreaterThan(0);
});

test('images without a registration of their own (kept before any map, or refused) are registered to a later map version they are part of, where other images hold most of their view: the graph model only', async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(async () => {
    const { gpu, core, blocks: lab } = window.lumicapLab!;
    const config = { ...lab.DEFAULT_SYNTHETIC, panoramaName: 'lebombo_1k.hdr', seed: 24, durationSeconds: 12, fps: 10, width: 320, height: 240, exposure: 'bracketed' as const, noise: true, encoding: 'png' as const, poseError: lab.REALISTIC_POSES };
    const source = await lab.SyntheticSource.create(gpu, config, 'look-around');
    const ibl = new lab.IblProcessor(gpu);
    const run = async (driftModel: 'graph' | 'independent') => {
      const pipeline = new lab.ProbePipeline(gpu, core, ibl, source.cameraResponse, { faceSize: 32, driftModel });
      const capture = pipeline.capture;
      for (let i = 0; i < source.frameCount; i++) {
        capture.onFrame(await source.frame(i), source.capabilities);
        await capture.settleDrift();
      }
      capture.finishPendingWork();
      await capture.settleDrift();
      // A registration aligned partly with its own image is one made again (retry): at keep time an image is in no map yet.
      const own = capture.driftTrace.flatMap((e) => (e.kind === 'registration' ? e.shares.filter(([id]) => id === e.imageId).map(([, w]) => ({ share: w, accepted: e.accepted })) : []));
      const out = { retried: capture.driftState!.retried, own };
      pipeline.dispose();
      return out;
    };
    const graph = await run('graph');
    const independent = await run('independent');
    ibl.dispose();
    source.dispose();
    return { graph, independent, maxOwnShare: lab.MAX_OWN_SHARE };
  });
  console.log(`retries: graph ${r.graph.retried} (own shares ${r.graph.own.map((o) => o.share.toFixed(2)).join(' ')}), independent ${r.independent.retried}`);
  expect(r.graph.retried).toBeGreaterThan(0);
  expect(r.graph.own.length, 'every retry answered and traced').toBe(r.graph.retried);
  for (const o of r.graph.own) expect(o.share).toBeLessThanOrEqual(r.maxOwnShare);
  expect(r.graph.own.filter((o) => o.accepted).length, 'some retried registrations accepted').toBeGreaterThan(0);
  expect(r.independent.retried, 'the independent model does not retry').toBe(0);
  expect(r.independent.own.length).toBe(0);
});
