// Live AR without a phone: IWER emulates a phone's immersive-ar session (one view, hit
// test, anchors) in headless Chromium, and a test-only camera shim provides raw camera
// access (synthetic frames of a fetched panorama at the emulated pose). The app's live
// code path runs as on a phone: session start, pose per frame, camera copy, core
// decisions, capture, probe build, hit-test placement, rendering and recording.
import { type Page, expect, test } from '@playwright/test';
import type { LumicapPageApi } from '../web/src/app/automation';
import { compareCubes } from '../web/src/lab/cubeMetrics';
import { SessionReader } from '../web/src/sources/sessionReader';
import { xrTestRuntimeScript } from './helpers/bundleXrRuntime';
import { decodeFaces } from './helpers/cubeReadback';
import { openLab } from './helpers/lab';

const FACE = 32;

/** The bytes behind the overlay's download link (the finished recording). */
async function downloadedRecording(page: Page): Promise<Uint8Array> {
  const b64 = await page.evaluate(async () => {
    const b = new Uint8Array(await (await fetch((document.getElementById('ar-download') as HTMLAnchorElement).href)).arrayBuffer());
    let s = '';
    for (let k = 0; k < b.length; k += 0x8000) s += String.fromCharCode(...b.subarray(k, k + 0x8000));
    return btoa(s);
  });
  return new Uint8Array(Buffer.from(b64, 'base64'));
}

async function openWithXr(page: Page, query: string): Promise<void> {
  await page.addInitScript({ content: await xrTestRuntimeScript() });
  await page.goto(`/?autoplay=0&${query}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
}

async function enterAr(page: Page): Promise<void> {
  await page.click('#enter-ar');
  await page.waitForFunction(() => document.body.dataset.ar === 'running' || document.body.dataset.ar === 'failed', null, { timeout: 60000 });
  expect(await page.evaluate(() => document.body.dataset.ar), await page.locator('#ar-message').textContent() ?? '').toBe('running');
}

test('live AR under IWER: camera frames are captured, a probe is built, the placed object is lit by it, and the recording replays to the same map', async ({ page }) => {
  test.setTimeout(480000);
  // Without the drift correction on both sides: live, its registrations land on whichever
  // frame the worker answers by (the replay settles each frame's), so with it the two maps
  // differed by 0.04-0.16 log RMSE from timing alone; this test is about what the file
  // holds. The correction in live AR is exercised by the other live tests (default on).
  await openWithXr(page, `face=${FACE}&drift=off`);
  await page.waitForFunction(() => (window as unknown as { __xrTest: { ready: boolean } }).__xrTest.ready);
  // Recording from the first frame: every frame the core keeps is in the file.
  await page.check('#ar-record-start');
  await enterAr(page);
  await expect(page.locator('#ar-record')).toHaveText('Stop recording');
  await page.evaluate(() => (window as unknown as { __xrTest: { startLookAround(): void } }).__xrTest.startLookAround());
  // The first build: at least 4 ready cones of 3 images each, 0.5 s apart (exposure unknown).
  await page.waitForFunction(() => (window.lumicap!.live()?.builtProbes ?? 0) > 0, null, { timeout: 300000, polling: 500 });
  await page.waitForFunction(() => window.lumicap!.live() && document.getElementById('ar-progress')!.textContent!.includes('tap or Place'), null, { timeout: 60000 });
  await expect(page.locator('#ar-progress')).toContainText('HDR capture'); // the mode chosen before entering AR
  await page.click('#ar-place');
  await page.waitForFunction(() => document.getElementById('ar-lighting')!.textContent!.includes('probe'), null, { timeout: 60000 });
  const live = await page.evaluate(() => {
    const l = window.lumicap!;
    const probe = l.state().capture!.litProbes[0]!;
    const gl = (document.getElementById('view') as HTMLCanvasElement).getContext('webgl2')!;
    // Object pixels in the XR layer (drawn over a transparent clear): the object is there.
    const px = new Uint8Array(gl.drawingBufferWidth * gl.drawingBufferHeight * 4);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.readPixels(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let objectPixels = 0;
    // (its shadow on the floor is black: only the object has colour)
    for (let i = 0; i < px.length; i += 4) if (px[i + 3]! > 0 && px[i]! + px[i + 1]! + px[i + 2]! > 0) objectPixels++;
    const lightingText = document.getElementById('ar-lighting')!.textContent;
    // In one turn, with no XR frame in between: the probe built from every image kept so
    // far, and Stop recording (the file then holds exactly those kept frames, and context).
    l.buildNow(probe);
    const faces = l.probeMap(probe)!;
    document.getElementById('ar-record')!.click();
    const status = l.live()!;
    return { probe, faces, objectPixels, anchor: l.state().anchor, lighting: lightingText, kept: status.kept, readyCones: status.readyCones };
  });
  console.log(`live: probe ${live.probe} built from ${live.kept} kept images (${live.readyCones} ready cones); object at ${live.anchor?.map((v) => v.toFixed(2))}, ${live.objectPixels} object pixels; ${live.lighting}`);
  // The object is drawn (colour only where it is: the XR layer is cleared transparent, the shadow is black).
  // How much of it is in view depends on when the first build lets the test place it
  // (about 4 s into the look-around since the first build no longer waits for 4 ready
  // cones) and where the look-around has turned since: 50 pixels were seen, 20 is no stray edge.
  expect(live.objectPixels).toBeGreaterThan(20);
  expect(live.anchor![1]).toBeCloseTo(0, 3); // on the floor the hit test found
  // The recording stopped: the download appears; the file is a valid session.
  await expect(page.locator('#ar-download')).toBeVisible({ timeout: 60000 });
  const recording = await page.evaluate(async () => {
    const bytes = new Uint8Array(await (await fetch((document.getElementById('ar-download') as HTMLAnchorElement).href)).arrayBuffer());
    let s = '';
    for (let k = 0; k < bytes.length; k += 0x8000) s += String.fromCharCode(...bytes.subarray(k, k + 0x8000));
    return btoa(s);
  });
  // The recorded frames through a fresh capture in the lab, as a replay of the file would.
  const lab = await page.context().newPage();
  await openLab(lab);
  const replay = await lab.evaluate(async ({ face, probe, recording }) => {
    const { gl, gpu, core, blocks: b } = window.lumicapLab!;
    const bytes = Uint8Array.from(atob(recording), (c) => c.charCodeAt(0));
    const source = await b.replaySourceFromBytes(bytes);
    const m = source.reader.manifest;
    const ibl = new b.IblProcessor(gpu);
    const pipeline = await b.captureSource(gpu, core, ibl, source, { faceSize: face, driftCorrection: false });
    const built = pipeline.capture.builtProbes().map((x) => x.probe);
    const target = built.includes(probe) ? probe : built[0]!;
    const faces = b.readFaces(gl, pipeline.capture.probeMaps(target)!.radiance!).map(b.floatsToBase64);
    pipeline.dispose();
    ibl.dispose();
    return { frames: m.frames.length, device: m.device, intrinsics: m.intrinsics, faces, built, bytes: bytes.length };
  }, { face: FACE, probe: live.probe, recording });
  console.log(`recording: ${replay.frames} frames, ${(replay.bytes / 1e6).toFixed(2)} MB; replay built probes ${replay.built.join(', ')}`);
  expect(replay.frames).toBeGreaterThan(10);
  expect(replay.device.capabilities).toEqual({ canSetExposure: false, knowsResponse: false });
  expect(replay.device.exposureControl?.status).toBeDefined();
  expect(replay.intrinsics.width).toBe(320);
  // The replayed map against the live one, over texels both cover, after the scale fit.
  const q = compareCubes(decodeFaces(replay.faces), decodeFaces(live.faces), FACE);
  console.log(`replay vs live map: coverage ${q.coverage.toFixed(3)}, log RMSE ${q.logRmse.toFixed(4)}, scale ${q.scale.toFixed(3)}`);
  expect(q.coverage).toBeGreaterThan(0.05);
  // 0.15: the recording holds the kept frames as JPEG (q 0.9) plus context frames, so
  // the replay's core may keep a few different frames of the same cones; a wrong pose,
  // orientation or flip in recording would put different scenery in each texel (> 0.5).
  expect(q.logRmse).toBeLessThan(0.15);
});

/** The shim's camera (e2e/helpers/xrTestRuntime.ts): lebombo, 320x240, S-curve, radiance x 100. */
const SHIM = { panorama: 'lebombo_1k.hdr', width: 320, height: 240, radianceScale: 100, response: 'lumicap-s-curve' as const };

/** Enters AR, looks around until a probe is built, then builds it from every kept image and reads it. */
async function liveProbe(page: Page, query: string): Promise<{ faces: string[]; state: ReturnType<LumicapPageApi['state']>; openCvCallsAtLoad: number }> {
  await openWithXr(page, query);
  await page.waitForFunction(() => (window as unknown as { __xrTest: { ready: boolean } }).__xrTest.ready);
  // The main thread's core after the start-up self-check (its one alignEcc), before any capture.
  const openCvCallsAtLoad = await page.evaluate(() => window.lumicap!.state().mainThreadOpenCvCalls);
  await enterAr(page);
  await page.evaluate(() => (window as unknown as { __xrTest: { startLookAround(): void } }).__xrTest.startLookAround());
  await page.waitForFunction(() => (window.lumicap!.live()?.builtProbes ?? 0) > 0, null, { timeout: 300000, polling: 500 });
  const probe = await page.evaluate(() => {
    const l = window.lumicap!;
    const probe = l.state().capture!.litProbes[0]!;
    l.buildNow(probe);
    return { faces: l.probeMap(probe)!, state: l.state() };
  });
  return { ...probe, openCvCallsAtLoad };
}

test('live AR with a camera that reports no exposure and no response: the probe from the pixels, with the stored calibration, beats t = 1 and sRGB', async ({ page }) => {
  test.setTimeout(900000);
  // The phone's calibration as the app would have stored it after its one bracket: the same
  // camera, three exposures of a still view, calibrated by the core (Debevec and Malik).
  await openLab(page);
  const lab = await page.evaluate(async ({ face, cam }) => {
    const { gl, gpu, core, blocks: b } = window.lumicapLab!;
    const pano = b.decodeHdr(new Uint8Array(await (await fetch(`data/hdri/${cam.panorama}`)).arrayBuffer()));
    const pass = new b.SyntheticCameraPass(gpu, pano, cam.width, cam.height);
    const k = { fx: 200, fy: 200, cx: cam.width / 2, cy: cam.height / 2, width: cam.width, height: cam.height };
    const pose = { position: [0, 1.5, 0] as [number, number, number], orientation: [0, 0.38, 0, 0.925] as [number, number, number, number] };
    const seconds = [1 / 2000, 1 / 500, 1 / 125];
    const images = seconds.map((t, i) => pass.render({ index: 1e6 + i, timestampSeconds: 0, truePose: pose, reportedPose: pose, exposureSeconds: t, exposureSource: 'requested', iso: 100 }, { intrinsics: k, response: cam.response, radianceScale: cam.radianceScale, noise: true, seed: 7 }).slice());
    pass.dispose();
    const cal = core.calibrateFromBracket(images, cam.width, cam.height, 4, seconds, 'paper');
    const truthCube = b.createCubeTarget(gl, face, gl.RGBA32F, 'truth');
    const toCube = new b.EquirectToCubePass(gpu, pano);
    toCube.run(truthCube, cam.radianceScale);
    const truth = b.readFaces(gl, truthCube).map(b.floatsToBase64);
    toCube.dispose();
    return { ok: cal.ok, message: cal.message, record: { model: cal.model, inverse: cal.inverse, seconds }, truth };
  }, { face: FACE, cam: SHIM });
  expect(lab.ok, lab.message).toBe(true);
  const truth = decodeFaces(lab.truth);
  // Seed this origin's IndexedDB with it, as the calibration step leaves it (calibrationStore.ts).
  await page.goto('/?autoplay=0');
  await page.evaluate(async (record) => {
    await new Promise<void>((resolve, reject) => {
      const req = indexedDB.open('lumicap', 1);
      req.onupgradeneeded = () => req.result.createObjectStore('calibrations', { keyPath: 'key' });
      req.onerror = () => reject(req.error);
      req.onsuccess = () => {
        const tx = req.result.transaction('calibrations', 'readwrite');
        tx.objectStore('calibrations').put({ ...record, key: `${navigator.userAgent} | environment camera`, version: 1, createdAt: new Date().toISOString() });
        tx.oncomplete = () => (req.result.close(), resolve());
        tx.onerror = () => reject(tx.error);
      };
    });
  }, lab.record);
  const pixels = await liveProbe(page, `face=${FACE}`);
  expect(pixels.state.calibration.origin).toBe('device'); // used without calibrating again
  expect(pixels.state.radiometry?.solves ?? 0).toBeGreaterThan(0);
  // Issue #16, acceptance 3: the solves ran in the core's worker, and the main thread's core
  // made no OpenCV call during the capture (opencv_entries.h counts every entry point).
  expect(pixels.state.radiometry?.solvesOn).toBe('worker');
  expect(pixels.openCvCallsAtLoad).toBeGreaterThan(0); // the self-check's alignEcc: the count counts
  expect(pixels.state.mainThreadOpenCvCalls).toBe(pixels.openCvCallsAtLoad);
  // The first version (solves on the main thread) for comparison: the same count moves.
  const onMain = await liveProbe(page, `face=${FACE}&solves=main`);
  expect(onMain.state.radiometry?.solvesOn).toBe('main');
  expect(onMain.state.mainThreadOpenCvCalls - onMain.openCvCallsAtLoad).toBeGreaterThanOrEqual(onMain.state.radiometry!.solves);
  console.log(`main thread's OpenCV calls during capture: solves in the worker ${pixels.state.mainThreadOpenCvCalls - pixels.openCvCallsAtLoad} (${pixels.state.radiometry!.solves} solves); on the main thread ${onMain.state.mainThreadOpenCvCalls - onMain.openCvCallsAtLoad} (${onMain.state.radiometry!.solves} solves)`);
  const none = await liveProbe(page, `face=${FACE}&radiometry=none`);
  expect(none.state.radiometry).toBeNull();
  const qp = compareCubes(decodeFaces(pixels.faces), truth, FACE);
  const qn = compareCubes(decodeFaces(none.faces), truth, FACE);
  console.log(`live probe vs the shim's panorama, covered texels: from the pixels (stored calibration) log RMSE ${qp.logRmse.toFixed(3)} over ${qp.coverage.toFixed(3)}; t = 1 and sRGB ${qn.logRmse.toFixed(3)} over ${qn.coverage.toFixed(3)}; ${JSON.stringify(pixels.state.radiometry)}`);
  expect(qp.coverage).toBeGreaterThan(0.05);
  // Acceptance: at least 2x better than what live capture did before; and near the truth
  // on its own (measured 0.097..0.111 when written; 0.2 leaves room for the shim's frame
  // timing, which follows the machine's speed). Measured 0.183-0.207 since, on the build
  // before the GL-state copy as on the one after it: a drift not yet explained.
  expect(qp.logRmse).toBeLessThan(0.5 * qn.logRmse);
  expect(qp.logRmse).toBeLessThan(0.2);
});

test('the page hidden and shown again during AR: capture and recording pause, resume, and nothing is lost', async ({ page }) => {
  test.setTimeout(300000);
  await openWithXr(page, `face=${FACE}`);
  await page.waitForFunction(() => (window as unknown as { __xrTest: { ready: boolean } }).__xrTest.ready);
  await page.check('#ar-record-start');
  await enterAr(page);
  await page.evaluate(() => (window as unknown as { __xrTest: { startLookAround(): void } }).__xrTest.startLookAround());
  await page.waitForFunction(() => (window.lumicap!.live()?.kept ?? 0) >= 3, null, { timeout: 120000, polling: 500 });
  type Device = { updateVisibilityState(s: string): void };
  await page.evaluate(() => (window as unknown as { __xrTest: { device: Device } }).__xrTest.device.updateVisibilityState('hidden'));
  await page.waitForFunction(() => window.lumicap!.live()?.paused === true, null, { timeout: 30000 });
  await expect(page.locator('#ar-overlay-message')).toContainText('Paused while hidden');
  // XR frames go on (IWER keeps producing them); nothing is captured or recorded (after
  // the JPEGs already on their way to the recorder are written).
  const atPause = await page.evaluate(() => window.lumicap!.live()!);
  await page.waitForFunction((n) => window.lumicap!.live()!.frames > n + 10 && window.lumicap!.live()!.recording!.encoding === 0, atPause.frames, { timeout: 60000 });
  const hidden = await page.evaluate(() => window.lumicap!.live()!);
  expect(hidden.cameraFrames).toBe(atPause.cameraFrames);
  await page.waitForFunction((n) => window.lumicap!.live()!.frames > n + 30, hidden.frames, { timeout: 60000 });
  const stillHidden = await page.evaluate(() => window.lumicap!.live()!);
  expect(stillHidden.cameraFrames).toBe(hidden.cameraFrames);
  expect(stillHidden.kept).toBe(hidden.kept);
  expect(stillHidden.recording!.frames).toBe(hidden.recording!.frames);
  await page.evaluate(() => (window as unknown as { __xrTest: { device: Device } }).__xrTest.device.updateVisibilityState('visible'));
  await page.waitForFunction(() => window.lumicap!.live()?.paused === false, null, { timeout: 30000 });
  await expect(page.locator('#ar-overlay-message')).toBeHidden();
  await page.waitForFunction((n) => window.lumicap!.live()!.cameraFrames > n + 5, hidden.cameraFrames, { timeout: 60000 });
  // The recording holds the frames from before and after, and is a valid session.
  await page.click('#ar-record');
  await expect(page.locator('#ar-download')).toBeVisible({ timeout: 60000 });
  const reader = SessionReader.fromBytes(await downloadedRecording(page));
  expect(reader.frameCount).toBeGreaterThan(hidden.recording!.frames); // frames recorded after it was shown again
});

// Storage running out while recording. Free space is what navigator.storage.estimate
// says, and a write can still fail: both are stubbed (window.__storageFree, __failWrites).
async function recordWithStorageStub(page: Page): Promise<void> {
  await page.addInitScript(() => {
    const w = window as unknown as { __storageFree?: number; __failWrites?: boolean };
    const estimate = StorageManager.prototype.estimate;
    StorageManager.prototype.estimate = async function (this: StorageManager) {
      const e = await estimate.call(this);
      const free = Math.min(w.__storageFree ?? Infinity, (e.quota ?? 0) - (e.usage ?? 0));
      return { ...e, quota: (e.usage ?? 0) + free };
    };
    const write = FileSystemWritableFileStream.prototype.write;
    FileSystemWritableFileStream.prototype.write = function (this: FileSystemWritableFileStream, data: FileSystemWriteChunkType) {
      return w.__failWrites ? Promise.reject(new DOMException('the quota has been exceeded', 'QuotaExceededError')) : write.call(this, data);
    };
  });
  await openWithXr(page, `face=${FACE}`);
  await page.waitForFunction(() => (window as unknown as { __xrTest: { ready: boolean } }).__xrTest.ready);
  await page.check('#ar-record-start');
  await enterAr(page);
  await page.evaluate(() => (window as unknown as { __xrTest: { startLookAround(): void } }).__xrTest.startLookAround());
  await page.waitForFunction(() => (window.lumicap!.live()?.recording?.frames ?? 0) >= 3, null, { timeout: 120000, polling: 500 });
}

test('storage nearly full while recording: the recording finishes itself as a valid session and capture goes on', async ({ page }) => {
  test.setTimeout(300000);
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await recordWithStorageStub(page);
  await page.evaluate(() => ((window as unknown as { __storageFree: number }).__storageFree = 2 ** 20));
  await expect(page.locator('#ar-download')).toBeVisible({ timeout: 60000 });
  await expect(page.locator('#ar-overlay-message')).toContainText("Recording stopped after");
  await expect(page.locator('#ar-overlay-message')).toContainText("the device's storage is nearly full (1 MB left)");
  await expect(page.locator('#ar-record')).toHaveText('Record');
  const stated = Number((await page.locator('#ar-overlay-message').textContent())!.match(/after (\d+) frames/)![1]);
  const reader = SessionReader.fromBytes(await downloadedRecording(page));
  expect(reader.frameCount).toBeGreaterThanOrEqual(3);
  expect(reader.frameCount).toBeGreaterThanOrEqual(stated); // frames encoding when it stopped are written too
  const at = await page.evaluate(() => window.lumicap!.live()!.cameraFrames);
  await page.waitForFunction((n) => window.lumicap!.live()!.cameraFrames > n + 5, at, { timeout: 60000 });
  expect(await page.evaluate(() => window.lumicap!.live()!.recording)).toBeNull();
  expect(errors).toEqual([]);
});

test('a write that fails (quota exceeded) stops the recording with a message; capture goes on', async ({ page }) => {
  test.setTimeout(300000);
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await recordWithStorageStub(page);
  await page.evaluate(() => ((window as unknown as { __failWrites: boolean }).__failWrites = true));
  await expect(page.locator('#ar-overlay-message')).toContainText('Recording failed: recording could not be written: the quota has been exceeded', { timeout: 60000 });
  await expect(page.locator('#ar-record')).toHaveText('Record');
  const at = await page.evaluate(() => window.lumicap!.live()!.cameraFrames);
  await page.waitForFunction((n) => window.lumicap!.live()!.cameraFrames > n + 5, at, { timeout: 60000 });
  expect(await page.evaluate(() => window.lumicap!.live()!.recording)).toBeNull();
  expect(errors).toEqual([]);
});

test('without WebXR, or where the browser cannot do immersive AR, Enter AR explains why and the demo keeps working', async ({ page }) => {
  // No WebXR at all.
  await page.addInitScript(() => Object.defineProperty(Navigator.prototype, 'xr', { get: () => undefined, configurable: true }));
  await page.goto('/?autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.click('#enter-ar');
  await expect(page.locator('#ar-message')).toContainText('no WebXR');
  await expect(page.locator('#ar-message')).toContainText('demo');
  expect(await page.evaluate(() => document.body.dataset.ar)).toBe('unavailable');
  await page.click('#play');
  await page.waitForFunction(() => (window.lumicap!.state().framesShown ?? 0) > 3);
});

test("Debian Chromium's own WebXR (no AR device) gives a clear message too", async ({ page }) => {
  await page.goto('/?autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.click('#enter-ar');
  await expect(page.locator('#ar-message')).toContainText(/immersive AR|WebXR/);
  await expect(page.locator('#ar-message')).toContainText('demo');
});

test('permission denied: a clear message, nothing broken', async ({ page }) => {
  await openWithXr(page, 'xrtest=deny');
  await page.click('#enter-ar');
  await page.waitForFunction(() => document.body.dataset.ar === 'failed');
  await expect(page.locator('#ar-message')).toContainText('not allowed');
  await expect(page.locator('#ar-message')).toContainText('denied');
  await page.click('#play');
  await page.waitForFunction(() => (window.lumicap!.state().framesShown ?? 0) > 3);
});

test('no camera access: AR runs, and the overlay says capture needs camera access', async ({ page }) => {
  await openWithXr(page, 'xrtest=no-camera');
  await enterAr(page);
  await expect(page.locator('#ar-overlay-message')).toContainText('Camera access is not available', { timeout: 60000 });
  await page.click('#ar-exit');
  await page.waitForFunction(() => document.body.dataset.ar === 'ended');
  // Back to the demo.
  await page.waitForFunction(() => (window.lumicap!.state().framesShown ?? 0) > 3, null, { timeout: 60000 });
});

test('recording streams to OPFS: a 5-minute session (synthetic stand-in) keeps memory bounded and gives a valid session', async ({ page }) => {
  test.setTimeout(300000);
  await openLab(page);
  const r = await page.evaluate(async () => {
    const { gl, gpu, blocks: lab } = window.lumicapLab!;
    const pano = lab.decodeHdr(new Uint8Array(await (await fetch('data/hdri/lebombo_1k.hdr')).arrayBuffer()));
    const w = 640;
    const h = 480;
    const camera = new lab.SyntheticCameraPass(gpu, pano, w, h);
    const k = { fx: 512, fy: 512, cx: 320, cy: 240, width: w, height: h };
    const texture = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, w, h);
    const root = await navigator.storage.getDirectory();
    const name = 'lumicap-test-recording.zip';
    await root.removeEntry(name).catch(() => {});
    const recorder = new lab.LiveRecorder(await lab.opfsRecordingFile(name), (intrinsics) => ({ createdBy: 'test', device: { description: 'synthetic stand-in', capabilities: { canSetExposure: false, knowsResponse: false } }, intrinsics, cameraResponse: null }), new lab.CameraReadback(gl));
    // 5 minutes at 10 frames/s, looking around; every 8th frame "kept" (the core's rate in
    // the eval sessions), the recorder adds a context frame each second.
    let maxPending = 0;
    let lastContext = -Infinity;
    for (let i = 0; i < 3000; i++) {
      const t = i / 10;
      const kept = i % 8 === 0;
      const yaw = 0.3 * t;
      const pitch = 0.4 * Math.sin(0.2 * t);
      const q = [Math.cos(yaw / 2) * Math.sin(pitch / 2), Math.sin(yaw / 2) * Math.cos(pitch / 2), -Math.sin(yaw / 2) * Math.sin(pitch / 2), Math.cos(yaw / 2) * Math.cos(pitch / 2)] as [number, number, number, number];
      const pose = { position: [0, 1.5, 0] as [number, number, number], orientation: q };
      // The camera image is made only when the recorder will read it (the rest cost nothing there).
      if (kept || t - lastContext >= 1) {
        if (!kept) lastContext = t;
        const top = camera.render({ index: i, timestampSeconds: t, truePose: pose, reportedPose: pose, exposureSeconds: 0.25, exposureSource: 'unknown', iso: 100 }, { intrinsics: k, response: 'srgb', radianceScale: 1, noise: true, seed: i });
        const rows = new Uint8Array(top.length);
        for (let y = 0; y < h; y++) rows.set(top.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
        gl.bindTexture(gl.TEXTURE_2D, texture);
        gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, rows);
      }
      recorder.offer({ index: i, timestampSeconds: t, worldFromCamera: pose, intrinsics: k, exposure: { seconds: 0, iso: 0, source: 'unknown' }, image: { width: w, height: h, texture } }, kept);
      maxPending = Math.max(maxPending, recorder.stats.pendingBytes + recorder.stats.encoding * w * h * 4);
      await new Promise((res) => setTimeout(res, 0)); // the frame loop yields, as rAF would
    }
    const { manifest, blob } = await recorder.stop();
    const stats = recorder.stats;
    const source = await lab.replaySourceFromBytes(new Uint8Array(await blob.arrayBuffer()));
    return { frames: manifest.frames.length, replayFrames: source.frameCount, fileBytes: blob.size, written: stats.writtenBytes, maxPendingBytes: stats.maxPendingBytes, maxInMemory: maxPending, duration: manifest.frames[manifest.frames.length - 1]!.t };
  });
  console.log(`recording: ${r.frames} frames over ${r.duration.toFixed(0)} s, ${(r.fileBytes / 1e6).toFixed(1)} MB on OPFS; at most ${(r.maxPendingBytes / 1e6).toFixed(2)} MB waiting to be written, ${(r.maxInMemory / 1e6).toFixed(2)} MB with frames being encoded`);
  expect(r.replayFrames).toBe(r.frames); // the file reads back as a valid session
  expect(r.frames).toBeGreaterThanOrEqual(375 + 200); // 375 kept, and context frames about once a second between them
  expect(r.duration).toBeGreaterThan(299);
  expect(r.fileBytes).toBe(r.written);
  // Bounded: what waits in memory (chunks not yet on disk plus frames being encoded) stays
  // a few frames' worth, far below the file (an in-memory recording would hold all of it).
  expect(r.maxInMemory).toBeLessThan(16e6);
  expect(r.maxInMemory).toBeLessThan(r.fileBytes / 4);
});

test("the platform's light estimate (SH9 radiance) becomes a probe that stands in for the static room", async ({ page }) => {
  await openLab(page);
  // L(d) = a + b d.y per channel: coefficients c0 = a / Y00, c1 (the y term) = b / Y1.
  const a = [1.0, 0.8, 0.6];
  const b = [0.5, 0.3, 0.1];
  const r = await page.evaluate(({ a, b }) => {
    const { gl, gpu, blocks: lab } = window.lumicapLab!;
    const c = new Float32Array(27);
    for (let ch = 0; ch < 3; ch++) {
      c[ch] = a[ch]! / 0.282094791773878;
      c[3 + ch] = b[ch]! / 0.48860251190292;
    }
    const cube = lab.createCubeTarget(gl, 16, gl.RGBA32F, 'sh test');
    new lab.ShToCubePass(gpu).run(c, cube);
    const faces = [0, 1, 2, 3, 4, 5].map((f) => Array.from(lab.readFace(gl, cube, f)));
    const ibl = new lab.IblProcessor(gpu);
    const lighting = new lab.SceneLighting(gpu, ibl);
    lighting.setPlatformSh(c);
    const choice = lighting.choose(null, [0, 0, 0], 1, 0);
    const sh = ibl.readSh9(choice.a.lighting);
    lighting.reset();
    const after = lighting.choose(null, [0, 0, 0], 1, 0).description;
    lighting.dispose();
    ibl.dispose();
    return { faces, description: choice.description, sh, after };
  }, { a, b });
  const { texelDirection } = await import('../web/src/common/cubeMath');
  const { sh9Irradiance } = await import('../web/src/ibl/sh9');
  // Every texel is the SH function at its direction (float32 target: 1e-5).
  for (let f = 0; f < 6; f++) for (let j = 0; j < 16; j++) for (let i = 0; i < 16; i++) {
    const d = texelDirection(f, i, j, 16);
    for (let ch = 0; ch < 3; ch++) expect(Math.abs(r.faces[f]![(j * 16 + i) * 4 + ch]! - (a[ch]! + b[ch]! * d[1]!))).toBeLessThan(1e-5);
  }
  expect(r.description).toBe('platform light estimate');
  expect(r.after).toBe('static neutral environment'); // gone once the session resets
  // Its irradiance after the IBL processing: E(up) = pi a + 2 pi / 3 b (half-float cube, 32
  // texels: 1%).
  const e = sh9Irradiance(r.sh, [0, 1, 0]);
  for (let ch = 0; ch < 3; ch++) expect(Math.abs(e[ch]! / (Math.PI * a[ch]! + ((2 * Math.PI) / 3) * b[ch]!) - 1)).toBeLessThan(0.01);
});

// The platform's reflection cube map lights the object before the first probe: a 16-px
// RGBA16F source cube in the light probe's space, L(d') = 0.3 + 0.2 d'.y + 0.15 d'.x, the
// probe space turned 30 degrees about y from the capture's. A linear field's irradiance
// is exact in SH9: E(n) = pi 0.3 + 2 pi / 3 (0.2 n'.y + 0.15 n'.x), n' = probeFromCapture n.
test("the platform's reflection cube map lights the object before the first probe, rotated into the capture's space; the SH comes back without it", async ({ page }) => {
  await openLab(page);
  const yaw = (30 * Math.PI) / 180;
  const rotation = [Math.cos(yaw), 0, -Math.sin(yaw), 0, 1, 0, Math.sin(yaw), 0, Math.cos(yaw)]; // column-major
  const SH_CONSTANT = 0.5; // radiance of the SH before and after the cube
  const r = await page.evaluate(({ rotation, shConstant }) => {
    const { gl, gpu, blocks: lab } = window.lumicapLab!;
    const field = (d: readonly number[]) => 0.3 + 0.2 * d[1]! + 0.15 * d[0]!;
    const src = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, src);
    for (let f = 0; f < 6; f++) {
      const v = Array.from({ length: 256 }, (_, t) => field(lab.texelDirection(f, t % 16, Math.floor(t / 16), 16)));
      gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, gl.RGBA16F, 16, 16, 0, gl.RGBA, gl.FLOAT, Float32Array.from(v.flatMap((x) => [x, x, x, 1])));
    }
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
    const ibl = new lab.IblProcessor(gpu);
    const lighting = new lab.SceneLighting(gpu, ibl);
    const sh = new Float32Array(27);
    for (let c = 0; c < 3; c++) sh[c] = shConstant / 0.282094791773878;
    const read = () => {
      const choice = lighting.choose(null, [0, 0, 0], 1, 0);
      return { description: choice.description, sh: ibl.readSh9(choice.a.lighting) };
    };
    lighting.setPlatformSh(sh);
    const before = read();
    lighting.setPlatformReflection(src, new Float32Array(rotation));
    lighting.setPlatformSh(sh); // the SH's next update (once a second) waits behind the cube
    const cube = read();
    lighting.setPlatformReflection(null, new Float32Array(rotation));
    const after = read();
    lighting.dispose();
    ibl.dispose();
    gl.deleteTexture(src);
    return { before, cube, after };
  }, { rotation, shConstant: SH_CONSTANT });
  const { sh9Irradiance } = await import('../web/src/ibl/sh9');
  expect(r.before.description).toBe('platform light estimate');
  expect(r.cube.description).toBe('platform reflection cube');
  expect(r.after.description).toBe('platform light estimate');
  const toProbe = (n: readonly number[]) => [0, 1, 2].map((row) => rotation[row]! * n[0]! + rotation[3 + row]! * n[1]! + rotation[6 + row]! * n[2]!);
  const expected = (n: readonly number[]) => {
    const p = toProbe(n);
    return Math.PI * 0.3 + ((2 * Math.PI) / 3) * (0.2 * p[1]! + 0.15 * p[0]!);
  };
  // 26 directions: the axes, the face diagonals and the corners.
  const dirs: number[][] = [];
  for (const x of [-1, 0, 1]) for (const y of [-1, 0, 1]) for (const z of [-1, 0, 1]) if (x || y || z) dirs.push([x, y, z].map((v) => v / Math.hypot(x, y, z)));
  let worst = 0;
  let worstUnrotated = 0;
  for (const n of dirs) {
    const e = sh9Irradiance(r.cube.sh, n);
    const unrotated = Math.PI * 0.3 + ((2 * Math.PI) / 3) * (0.2 * n[1]! + 0.15 * n[0]!);
    for (let c = 0; c < 3; c++) {
      worst = Math.max(worst, Math.abs(e[c]! / expected(n) - 1));
      worstUnrotated = Math.max(worstUnrotated, Math.abs(e[c]! / unrotated - 1));
    }
    // Before the cube and after it is taken back: the SH's constant, E = pi L.
    for (const state of [r.before, r.after]) for (let c = 0; c < 3; c++) expect(Math.abs(sh9Irradiance(state.sh, n)[c]! / (Math.PI * SH_CONSTANT) - 1)).toBeLessThan(0.01);
  }
  // Half-float copy of a bilinear 16-px cube, then the IBL's SH9 from its 32-px mip: 1%.
  console.log(`platform cube lighting: worst relative irradiance error ${(100 * worst).toFixed(3)}% (ignoring the rotation: ${(100 * worstUnrotated).toFixed(1)}%)`);
  expect(worst).toBeLessThan(0.01);
  expect(worstUnrotated, 'a cube that ignored the rotation would be caught').toBeGreaterThan(0.05);
});
