// Page-side pieces of `npm run bench` that the Node driver calls through the lab (the
// driver's own functions cannot run in the page: its compiler wraps them in helpers).
import type { ProbePipeline } from '../ibl/probePipeline';

/** Float32 data as base64, to carry it out of page.evaluate compactly. */
export function floatsToBase64(f: Float32Array): string {
  const u = new Uint8Array(f.buffer, f.byteOffset, f.byteLength);
  let s = '';
  for (let k = 0; k < u.length; k += 0x8000) s += String.fromCharCode(...u.subarray(k, k + 0x8000));
  return btoa(s);
}

/**
 * Waits for the GPU: gl.finish() and a one-texel readback of `level` of a cube texture
 * (what a timed run must end with, so its work is done when the clock stops).
 */
export function finishWithReadback(gl: WebGL2RenderingContext, cube: WebGLTexture, level: number): void {
  gl.finish();
  const fb = gl.createFramebuffer()!;
  gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_NEGATIVE_Z, cube, level);
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.FLOAT, new Float32Array(4));
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  gl.deleteFramebuffer(fb);
}

/**
 * A full rebuild of the probe with the most kept images (accumulate, extract, mips, SH9,
 * irradiance cube, prefilter), run at once with buildNow; each run ends with gl.finish()
 * and a one-texel readback of the last prefilter level. Median of `repetitions` after a warm-up.
 */
export function timeRebuild(gl: WebGL2RenderingContext, pipeline: ProbePipeline, repetitions: number) {
  const engine = pipeline.capture;
  const built = engine.builtProbes();
  if (built.length === 0) throw new Error('the replay built no probe');
  const best = built.map((m) => ({ probe: m.probe, images: engine.scheduler.buildPlan(m.probe).length })).sort((a, b) => b.images - a.images)[0]!;
  const once = () => {
    const t0 = performance.now();
    engine.buildNow(best.probe);
    const l = pipeline.lightingOf(best.probe)!;
    finishWithReadback(gl, l.specular, l.levels - 1);
    return performance.now() - t0;
  };
  const median = () => {
    once();
    const samples = Array.from({ length: repetitions }, once);
    return { samples, median: [...samples].sort((a, b) => a - b)[Math.floor(samples.length / 2)]! };
  };
  const withFill = median();
  // The same rebuild with the thesis's flat fill: what the hole fill costs.
  const fill = engine.options.fill;
  engine.options.fill = 'ambient';
  const flat = median();
  engine.options.fill = fill;
  return { faceSize: engine.options.faceSize, images: best.images, fill, medianMs: withFill.median, samplesMs: withFill.samples, flatFillMedianMs: flat.median };
}
