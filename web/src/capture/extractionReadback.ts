// What a build's extraction needs on the CPU (the ambient colour; HDR: the clip counts and,
// with clipped-source estimation, the map) and when it is read. 'deferred' (ours): a
// fenced read queued with the extraction (gpu/fencedRead.ts) and collected by the build
// queue on a later frame, so the extraction's frame does not wait for the GPU to finish
// everything queued before it. 'sync': readPixels on the extraction's frame (the first
// version), for comparison (`npm run bench -- --only copies`).
//
// When a deferred read is collected (CaptureOptions.extractionReadFrames): by default on
// the first frame after its fence has passed (extractionReady), at most
// MAX_EXTRACTION_WAIT_FRAMES frames after the extraction, then waited for; or exactly a
// set number of frames after it, fence or not, so a replay builds on the same frames on
// any machine (the eval: `npm run eval` stays deterministic). A collection whose fence
// had not passed waits for the GPU and is counted.
import { type FencedRead, type ReadRect, collectFencedRead, discardFencedRead, fencePassed, requestFencedRead } from '../gpu/fencedRead';

export type ExtractionReadbackMode = 'deferred' | 'sync';

/**
 * The most frames a deferred read waits for its fence before it is collected anyway (the
 * IBL of a new map must start): 2 s at 60 frames per second.
 */
export const MAX_EXTRACTION_WAIT_FRAMES = 120;

/** When the eval collects its deferred reads (CaptureOptions.extractionReadFrames): two frames, a phone GPU's usual latency behind the page. */
export const EVAL_EXTRACTION_READ_FRAMES = 2;

export class ExtractionReadback {
  private pending: FencedRead | null = null;
  /** Deferred reads collected, and how many of them had to wait for the GPU (fence not yet passed). */
  readonly stats = { collected: 0, waited: 0 };

  constructor(
    private readonly gl: WebGL2RenderingContext,
    readonly mode: ExtractionReadbackMode,
  ) {}

  /** Deferred: queues the fenced read of `rects` (evaluated only then); sync: nothing, the caller reads at collection. */
  request(rects: () => ReadRect[]): void {
    if (this.pending) throw new Error('an extraction read was requested before the previous one was collected');
    if (this.mode === 'deferred') this.pending = requestFencedRead(this.gl, rects());
  }

  /** Whether a requested read's fence has passed (collecting it then does not wait for the GPU); false without one. */
  get fencePassed(): boolean {
    return this.pending !== null && fencePassed(this.gl, this.pending);
  }

  /** Deferred: the requested rectangles' floats in order (waits if the GPU is behind); sync: null (read now yourself). */
  collect(): Float32Array[] | null {
    const p = this.pending;
    if (!p) {
      if (this.mode === 'deferred') throw new Error('an extraction read was collected without a request');
      return null;
    }
    this.pending = null;
    if (!fencePassed(this.gl, p)) this.stats.waited++;
    this.stats.collected++;
    return collectFencedRead(this.gl, p);
  }

  /** Drops a read not collected (the strategy is disposed). */
  dispose(): void {
    if (this.pending) discardFencedRead(this.gl, this.pending);
    this.pending = null;
  }
}
