// A lost WebGL context (WEBGL_lose_context) during capture: the page keeps running,
// the context is restored, rendering resumes and the probe built before the loss is
// still there, the same map, lighting the object.
import { expect, test } from '@playwright/test';
import { decodeFaces } from './helpers/cubeReadback';

test('context loss during capture: rendering resumes and the built probe is still used', async ({ page }) => {
  test.setTimeout(300000);
  await page.goto('/?session=data/sessions/demo.zip&speed=max&face=64');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.evaluate(() => window.lumicap!.player.setLoop(true));
  // A built map whose CPU copy is kept (what a lost context can bring back).
  await page.waitForFunction(() => (window.lumicap!.state().capture?.savedProbes ?? 0) > 0, null, { timeout: 240000, polling: 200 });
  // Paused from here to the restore: with a hole fill a later build or refill may rewrite
  // the map (the restored map is a previous map like any other), so the comparison is of
  // the map lost against the map restored, with no frame in between.
  // Paused between builds: a map being rebuilt (its IBL steps spread over frames) has no
  // CPU copy of its new content yet, and the drift correction's rebuilds for moved images
  // make that likelier, so pause only when no build or IBL is in flight.
  let before: { probe: number; faces: string[]; frames: number } | null = null;
  for (let attempt = 0; attempt < 2000 && !before; attempt++) {
    before = await page.evaluate(() => {
      const l = window.lumicap!;
      const c = l.state().capture!;
      if (c.building !== null || c.processingIbl !== null) return null;
      l.player.pause();
      l.flushCpuCopies(); // copies are asynchronous: the one of the map shown may be in flight
      const probe = l.state().capture!.litProbes[0]!;
      return { probe, faces: l.probeMap(probe)!, frames: l.state().framesShown };
    });
    if (!before) await page.waitForTimeout(20);
  }
  if (!before) throw new Error('the capture never paused between builds');
  // Lose the context while playing (capture running), then let the browser restore it.
  const canvas = page.locator('#view');
  await canvas.evaluate((c: HTMLCanvasElement) => {
    const ext = c.getContext('webgl2')!.getExtension('WEBGL_lose_context')!;
    (window as unknown as { loseExt: WEBGL_lose_context }).loseExt = ext;
    ext.loseContext();
  });
  await page.waitForFunction(() => window.lumicap!.state().gpu.lost);
  await expect(page.locator('#message')).toContainText('GPU context was lost');
  await page.evaluate(() => (window as unknown as { loseExt: WEBGL_lose_context }).loseExt.restoreContext());
  await page.waitForFunction(() => window.lumicap!.state().gpu.restores === 1, null, { timeout: 60000 });
  const restored = await page.evaluate((probe) => window.lumicap!.probeMap(probe)!, before.probe);
  const framesAtRestore = await page.evaluate(() => {
    window.lumicap!.player.play();
    return window.lumicap!.state().framesShown;
  });
  // Rendering resumes: more frames shown, the object lit by the same probe.
  await page.waitForFunction((n) => window.lumicap!.state().framesShown > n + 5, framesAtRestore, { timeout: 60000 });
  await page.waitForFunction(() => /probe/.test(document.getElementById('lighting-info')!.textContent ?? ''), null, { timeout: 30000 });
  const after = await page.evaluate((probe) => {
    const l = window.lumicap!;
    const gl = (document.getElementById('view') as HTMLCanvasElement).getContext('webgl2')!;
    const px = new Uint8Array(4 * 64 * 64);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.readPixels(gl.drawingBufferWidth / 2 - 32, gl.drawingBufferHeight / 2 - 32, 64, 64, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let lit = 0;
    for (let i = 0; i < px.length; i += 4) if (px[i]! + px[i + 1]! + px[i + 2]! > 30) lit++;
    return {
      hasLighting: l.state().capture!.litProbes.includes(probe),
      faces: l.probeMap(probe)!,
      lighting: document.getElementById('lighting-info')!.textContent,
      lit,
      message: document.getElementById('message')!.hidden,
    };
  }, before.probe);
  console.log(`after restore: ${after.lighting}; ${after.lit} of 4096 centre pixels lit`);
  expect(after.hasLighting).toBe(true);
  expect(after.message).toBe(true); // the loss message is gone
  expect(after.lit).toBeGreaterThan(1000); // the camera image and object are drawn again
  // The restored map is the map built before the loss, texel for texel (its CPU copy holds
  // the half-float values exactly).
  const a = decodeFaces(before.faces);
  const b = decodeFaces(restored);
  let worst = 0;
  for (let f = 0; f < 6; f++) for (let k = 0; k < a[f]!.length; k++) worst = Math.max(worst, Math.abs(a[f]![k]! - b[f]![k]!));
  expect(worst).toBe(0);
  // The object is lit by it ("probe 0", or with a neighbour "probes 0 and 1 by inverse distance").
  expect(after.lighting).toMatch(new RegExp(`\\bprobes? (\\d+ and )?${before.probe}\\b|\\bprobes ${before.probe} and\\b`));
});

test('the asynchronous CPU copy of a map is the map, texel for texel, and waits for the GPU', async ({ page }) => {
  const { openLab } = await import('./helpers/lab');
  await openLab(page);
  const r = await page.evaluate(async () => {
    const { gl, gpu, blocks: lab } = window.lumicapLab!;
    const pano = lab.decodeHdr(new Uint8Array(await (await fetch('data/hdri/kiara_1_dawn_1k.hdr')).arrayBuffer()));
    const store = new lab.ProbeStore(gl, 32);
    store.readback = 'async';
    const radiance = store.radianceTarget(7, 0);
    const toCube = new lab.EquirectToCubePass(gpu, pano);
    toCube.run(radiance);
    const original = lab.readFaces(gl, radiance);
    store.saveCpuCopy(7);
    const pendingAfterRequest = store.pendingCopyCount;
    // Poll on later frames until the fence signals (never waiting on the GPU).
    let frames = 0;
    while (store.pendingCopyCount > 0 && frames < 600) {
      await new Promise((done) => requestAnimationFrame(done));
      store.poll();
      frames++;
    }
    // The map changes after the copy was taken: the copy keeps the state at request time.
    toCube.run(radiance, 2);
    const restoredProbes = store.restoreGpu(gl); // the same context: made again from the copy
    lab.disposeTarget(gl, radiance); // (after a real loss the old cube died with the context)
    const restored = lab.readFaces(gl, store.get(7)!.radiance!);
    let worst = 0;
    for (let f = 0; f < 6; f++) for (let k = 0; k < original[f]!.length; k++) worst = Math.max(worst, Math.abs(restored[f]![k]! - original[f]![k]!));
    toCube.dispose();
    store.dispose();
    return { pendingAfterRequest, frames, restoredProbes, worst };
  });
  console.log(`async copy: collected after ${r.frames} frame(s); worst difference ${r.worst}`);
  expect(r.pendingAfterRequest).toBe(1);
  expect(r.frames).toBeLessThan(600);
  expect(r.restoredProbes).toEqual([7]);
  expect(r.worst).toBe(0);
});

// Lost in the middle of a probe's work: while its map is accumulated over several
// frames, and while its IBL (prefilter, irradiance) is processed. The page keeps
// running; after the restore, builds complete again and the object is lit by a probe.
for (const phase of ['building', 'processingIbl'] as const) {
  test(`context loss while a probe is ${phase === 'building' ? 'being built' : 'in IBL processing'}: capture goes on after the restore`, async ({ page }) => {
    test.setTimeout(300000);
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto('/?session=data/sessions/demo.zip&speed=max&face=64');
    await page.waitForFunction(() => document.body.dataset.ready === 'true');
    await page.evaluate(() => window.lumicap!.player.setLoop(true));
    // Lost in the same turn as the work is seen in progress, checked after every frame the
    // app shows (its 'frame' event): a build's accumulation spans as few as two frames, a
    // window that polling on animation frames can miss when frames are fast.
    await page.evaluate(
      (phase) =>
        new Promise<void>((resolve) => {
          const off = window.lumicap!.on('frame', () => {
            const c = window.lumicap!.state().capture;
            if (c === null || c[phase] === null) return;
            off();
            const ext = (document.getElementById('view') as HTMLCanvasElement).getContext('webgl2')!.getExtension('WEBGL_lose_context')!;
            (window as unknown as { loseExt: WEBGL_lose_context; lostDuring: number }).loseExt = ext;
            (window as unknown as { lostDuring: number }).lostDuring = c[phase]!;
            ext.loseContext();
            resolve();
          });
        }),
      phase,
    );
    await page.waitForFunction(() => window.lumicap!.state().gpu.lost);
    await expect(page.locator('#message')).toContainText('GPU context was lost');
    const buildsAtLoss = await page.evaluate(() => window.lumicap!.state().capture!.builds.length);
    await page.evaluate(() => (window as unknown as { loseExt: WEBGL_lose_context }).loseExt.restoreContext());
    await page.waitForFunction(() => window.lumicap!.state().gpu.restores === 1, null, { timeout: 60000 });
    // Builds complete again on the restored context, and the object is lit by a probe.
    await page.waitForFunction((n) => window.lumicap!.state().capture!.builds.length > n, buildsAtLoss, { timeout: 240000, polling: 500 });
    await page.waitForFunction(() => /probe/.test(document.getElementById('lighting-info')!.textContent ?? ''), null, { timeout: 60000 });
    await expect(page.locator('#message')).toBeHidden();
    expect(errors).toEqual([]);
  });
}
