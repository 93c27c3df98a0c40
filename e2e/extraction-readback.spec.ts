// A build's extraction reads back what the CPU needs (the ambient colour, the clip counts,
// the map for the clipped-source estimate). Deferred (the default), that read is fenced
// and collected on a later frame (once its fence has passed; the eval: two frames
// later), so the extraction's frame makes no synchronous read;
// 'sync' reads on that frame (the first version). Both must finish the same map.
import { expect, test } from '@playwright/test';
import { openLab } from './helpers/lab';

// rooitou_park: a sun clipped at every exposure, so the estimate (and its read of the map) runs.
const SCENE = 'synthetic=rooitou_park_1k.hdr&seed=5&duration=8&width=320&height=240&exposure=bracketed&encoding=png&poses=clean&trajectory=look-around';

test("deferred extraction reads: no synchronous read on a build's frames, and the same first map as reading on the frame", async ({ page }) => {
  test.setTimeout(600000);
  await openLab(page);
  const result = await page.evaluate(async (query) => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    // Counts synchronous reads (readPixels into client memory, no pixel-pack buffer bound)
    // and buffer reads, by wrapping the context's own methods.
    const counts = { syncReadPixels: 0, bufferReads: 0 };
    const readPixels = gl.readPixels.bind(gl) as (...a: unknown[]) => void;
    const getBufferSubData = gl.getBufferSubData.bind(gl) as (...a: unknown[]) => void;
    (gl as unknown as { readPixels: unknown }).readPixels = (...a: unknown[]) => {
      if (gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) === null) counts.syncReadPixels++;
      readPixels(...a);
    };
    (gl as unknown as { getBufferSubData: unknown }).getBufferSubData = (...a: unknown[]) => {
      counts.bufferReads++;
      getBufferSubData(...a);
    };
    const source = await lab.syntheticSourceFromQuery(gpu, query);
    const run = async (extractionReadback: 'deferred' | 'sync', extractionReadFrames: number | null = null) => {
      const ibl = new lab.IblProcessor(gpu);
      const pipeline = new lab.ProbePipeline(gpu, core, ibl, source.cameraResponse, { faceSize: 32, extractionReadback, extractionReadFrames, driftCorrection: false });
      const engine = pipeline.capture;
      engine.keepCpuCopies = false; // the map copies' own reads are not the extraction's
      const frames: Array<{ index: number; steps: number; syncReadPixels: number; bufferReads: number }> = [];
      let first: { frame: number; faces: number[][]; sources: string; ambient: number[] } | null = null;
      for (let i = 0; i < source.frameCount; i++) {
        const frame = await source.frame(i);
        const before = { ...counts, steps: engine.extractionSteps };
        pipeline.onFrame(frame, source.capabilities);
        lab.releaseFrame(frame);
        const steps = engine.extractionSteps - before.steps;
        if (steps > 0) frames.push({ index: i, steps, syncReadPixels: counts.syncReadPixels - before.syncReadPixels, bufferReads: counts.bufferReads - before.bufferReads });
        if (!first && engine.completedBuilds.length > 0) {
          const probe = engine.completedBuilds[0]!.probe;
          const maps = engine.probeMaps(probe)!;
          first = {
            frame: i,
            faces: [0, 1, 2, 3, 4, 5].map((f) => Array.from(lab.readFace(gl, maps.radiance!, f))),
            sources: JSON.stringify(maps.clipped?.sources ?? null),
            ambient: engine.lastAmbient(),
          };
        }
      }
      const reads = engine.extractionTiming.reads;
      pipeline.dispose();
      ibl.dispose();
      return { frames, first, reads };
    };
    // Collected exactly two frames later (the eval's way), and once the fence has passed (the app's).
    const deferred = await run('deferred', 2);
    const fenced = await run('deferred');
    const sync = await run('sync');
    source.dispose();
    return { deferred, fenced, sync };
  }, SCENE);
  const { deferred, fenced, sync } = result;
  console.log(`deferred, 2 frames: build frames ${JSON.stringify(deferred.frames)}; reads ${JSON.stringify(deferred.reads)}`);
  console.log(`deferred, once the fence has passed: build frames ${JSON.stringify(fenced.frames)}; reads ${JSON.stringify(fenced.reads)}`);
  console.log(`sync: build frames ${JSON.stringify(sync.frames)}`);
  expect(deferred.first).not.toBeNull();
  expect(sync.first).not.toBeNull();
  // The sun is clipped, so the estimate ran and read the map in both.
  expect(JSON.parse(deferred.first!.sources).length).toBeGreaterThan(0);
  // The first build is the same build in both (the frames before it are identical); its
  // read-back comes two frames later, so it finishes two frames later, and the same map,
  // bit for bit (the same values read, the same estimate).
  expect(deferred.first!.frame).toBe(sync.first!.frame + 2);
  expect(deferred.first!.sources).toBe(sync.first!.sources);
  expect(deferred.first!.ambient).toEqual(sync.first!.ambient);
  expect(deferred.first!.faces).toEqual(sync.first!.faces);
  // Deferred: no frame that extracted or finished a build read synchronously; each
  // finish read one buffer (its collection). Sync: the same frames do read (so the
  // count can fail): the ambient, six faces of counts and six of the map.
  for (const x of [deferred, fenced]) {
    expect(x.frames.length).toBeGreaterThan(1);
    for (const f of x.frames) expect(f.syncReadPixels).toBe(0);
    expect(x.frames.reduce((a, f) => a + f.bufferReads, 0)).toBe(x.reads.collected);
    expect(x.reads.collected).toBeGreaterThan(0);
  }
  // Collected once its fence has passed, a read does not wait (the fence is checked on the frame it is collected).
  expect(fenced.reads.waited).toBe(0);
  expect(fenced.first).not.toBeNull();
  expect(fenced.first!.frame).toBeGreaterThan(sync.first!.frame);
  expect(sync.frames.length).toBeGreaterThan(0);
  expect(sync.frames[0]!.syncReadPixels).toBeGreaterThanOrEqual(13);
});
