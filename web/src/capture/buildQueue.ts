// The build schedule (thesis 3.3.4, figure 4.4's processing side), time-sliced so
// rendering never stalls: the core names the probes whose build is due; one build runs
// at a time, a few images per frame (buildImagesPerFrame), then its extraction, whose
// read-back is collected on a later frame, once it is ready (extractionReadback.ts), to
// finish the map; then the work that depends on the new map (the IBL processing, given
// as PostBuildWork by the layer above) runs one unit per frame, and only when it is
// complete does the next build start. buildNow and finishPending run everything at
// once (tests, eval).

import type { LayeredTarget } from '../gpu/targets';

/** Work that follows a build of a probe's radiance map (the IBL processing). */
export interface PostBuildWork {
  /** The probe's map was (re)built: start the dependent work (its first unit may run now). */
  start(probe: number, radiance: LayeredTarget): void;
  /** Runs one unit of the started work; true when it is complete (then it is published). */
  step(): boolean;
  /** The probe whose work is in flight, if any. */
  readonly inFlight: number | null;
}

/** What the queue drives (the capture session). */
export interface BuildSteps {
  pendingBuilds(): number[];
  /**
   * Starts a build of `probe`; false when it must not run (its images were dropped);
   * 'wait' when it must wait for something on its way (the radiometry solve its images
   * need, in the worker): it is asked again on a later frame. `mayWait` is false when
   * everything runs now (buildNow, finishPending): it must start or refuse then.
   */
  begin(probe: number, mayWait: boolean): boolean | 'wait';
  /** Accumulates up to `imageBudget` images of the build in progress; true when all are in. */
  step(imageBudget: number): boolean;
  /** Extracts the build in progress into the probe's map (its read-back queued). */
  extract(): void;
  /** Whether the extraction's read-back may be collected now, `frames` frames after the extraction (0: its own frame). */
  extractionReady(frames: number): boolean;
  /** Collects the extraction's read-back, finishes the map and marks the probe built. */
  finish(): { probe: number; radiance: LayeredTarget };
  /** After a build and the start of its dependent work (the memory budget is checked here). */
  settle(): void;
  /** The dependent work of `probe` completed (its lighting is published). */
  completed(probe: number): void;
}

export class BuildQueue {
  private building: number | null = null;
  /** Frames since the extracted build's extraction (null: no build extracted). */
  private extractedFrames: number | null = null;
  /** Inside buildNow or finishPending: nothing may wait for a later frame. */
  private now = false;

  constructor(
    private readonly steps: BuildSteps,
    private readonly post: PostBuildWork | null,
    private readonly imagesPerFrame: number,
  ) {}

  /** The probe being built now (accumulating, or extracted and waiting for its read-back), if any. */
  get inProgress(): number | null {
    return this.building;
  }

  /** The probe whose dependent work (IBL) is in flight, if any. */
  get postInFlight(): number | null {
    return this.post?.inFlight ?? null;
  }

  /** One frame's share of work; returns true when a build finished now. */
  advance(imageBudget = this.imagesPerFrame): boolean {
    if (this.post && this.post.inFlight !== null) {
      const probe = this.post.inFlight;
      if (this.post.step()) this.steps.completed(probe);
      return false;
    }
    if (this.extractedFrames !== null) {
      if (!this.steps.extractionReady(++this.extractedFrames)) return false;
      this.finishExtracted();
      return true;
    }
    if (this.building === null) {
      const next = this.steps.pendingBuilds()[0];
      if (next === undefined || this.steps.begin(next, !this.now) !== true) return false;
      this.building = next;
    }
    if (!this.steps.step(imageBudget)) return false;
    this.steps.extract();
    this.extractedFrames = 0;
    if (!this.steps.extractionReady(0)) return false;
    this.finishExtracted();
    return true;
  }

  /** Builds a probe completely, now, dependent work included. */
  buildNow(probe: number): void {
    this.now = true;
    try {
      // A build waiting for its read-back is finished first, as one whose IBL is in flight:
      // the probe is then built again from every image kept so far.
      this.finishPost();
      if (this.building !== null && this.building !== probe) this.advance(Number.MAX_SAFE_INTEGER);
      this.finishPost();
      if (this.building === null) {
        if (this.steps.begin(probe, false) !== true) return;
        this.building = probe;
      }
      this.advance(Number.MAX_SAFE_INTEGER);
      this.finishPost();
    } finally {
      this.now = false;
    }
  }

  /** Runs every due build and its dependent work to completion now (end of a session, eval). */
  finishPending(): void {
    this.now = true;
    try {
      this.finishPost();
      for (let guard = 0; guard < 10000 && (this.building !== null || this.steps.pendingBuilds().length > 0); guard++) {
        this.advance(Number.MAX_SAFE_INTEGER); // a refused build leaves the pending list too
        this.finishPost();
      }
      this.finishPost();
    } finally {
      this.now = false;
    }
  }

  /** Finishes what is already on its way, now: a build waiting for its read-back, and the dependent work in flight (no new build starts). */
  finishInFlight(): void {
    this.finishPost();
  }

  /** Drops the build in progress, extracted or not (a lost context: it starts over). */
  reset(): void {
    this.building = null;
    this.extractedFrames = null;
  }

  /** The extracted build's map finished (its read-back collected now) and its dependent work started. */
  private finishExtracted(): void {
    this.extractedFrames = null;
    const { probe, radiance } = this.steps.finish();
    this.post?.start(probe, radiance);
    this.building = null;
    this.steps.settle();
  }

  /** An extracted build finished and every dependent work run to completion. */
  private finishPost(): void {
    if (this.extractedFrames !== null) this.finishExtracted();
    while (this.post && this.post.inFlight !== null) {
      const probe = this.post.inFlight;
      if (this.post.step()) this.steps.completed(probe);
    }
  }
}
