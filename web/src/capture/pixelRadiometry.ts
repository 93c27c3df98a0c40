// Exposure and camera response from the pixels, for sources that give neither (a phone in
// WebXR): the core's RadiometryStore (wasm-core/include/lumicap/radiometry.h) holds a
// 64x48 box-filtered thumbnail of every kept image with its rotation, and solves
// relative exposures (gain compensation over the images' overlaps, Brown and Lowe 2007)
// and, unless the source gives it, a per-channel inverse response (generalised-gamma
// model on f^-1, Ng et al. 2007). Overlaps only ever give ratios, so the response is
// known up to an exponent (Grossberg and Nayar 2003): the prior fixes it, sRGB unless a
// calibration from a bracket (the thesis's method, bracket_calibration.h) is given.
//
//   per frame   a thumbnail of the frame, its exposure estimated against the last solve
//               (ExposureSource 'estimated': the scheduler keeps the most different
//               exposures per cone);
//   kept image  its thumbnail into the store;
//   build       a solve: every stored image's exposure and the response, which the
//               accumulation then uses (and the object's rendering, through the response).
// One exposure scale for the whole session: each solve's gauge is matched to the
// previous solve's on the images both know (the first image may be gone by then).
//
// Where the solve runs (issue #16): with a worker (the default), the worker's copy of the
// store solves (OpenCV) and this thread's store adopts the answer, so the per-frame
// estimates, which stay here for the scheduler's decision of the same frame, answer
// exactly as if this store had solved. The answer comes on a later frame; the capture
// applies it between builds (captureSession.ts). Without a worker, or once it has failed,
// this thread solves, at once, as the first version did (`radiometryThread: 'main'`).
import { type CoreWorker, solvePrior } from '../core/coreWorker';
import type { LumicapCoreModule, RadiometryOptionsData, RadiometrySolution, RadiometryStoreHandle, ResponseModelData, ResponseTableData } from '../core/lumicap_core';
import type { GpuContext } from '../gpu/gpuContext';
import { BoxDownsamplePass, type Thumbnail } from '../gpu/passes/boxDownsample';
import type { Pose } from '../common/camera';
import type { Frame } from '../sources/frame';
import type { CameraResponse } from '../sources/sessionSchema';
import type { StoredImage } from './imageStore';
import { inverseResponseChannels } from './inverseResponseTexture';

/** Thumbnail width: 64 x 48 for a 320 x 240 kept image (box factor 5). */
export const THUMBNAIL_WIDTH = 64;

/**
 * Images kept since the last solve after which a solve is worth its cost outside a build:
 * often while there are few (new frames need solved neighbours to be estimated against),
 * then every few images (a solve of 160 images costs ~30-60 ms natively, more in wasm).
 */
const solveAfterNewImages = (stored: number) => (stored < 24 ? 2 : 8);

/** A failed estimate falls back to the last good one this recent (auto-exposure moves slowly). */
const ESTIMATE_HOLD_SECONDS = 1;

export interface RadiometryState {
  /** Solves so far. */
  solves: number;
  lastSolve: RadiometrySolution | null;
  /** Images the store holds. */
  images: number;
  /** Why the last solve or estimate failed, or a note. */
  message: string;
  /** Where solves run now: 'worker', or 'main' (asked for, or after the worker failed). */
  solvesOn: 'worker' | 'main';
  /** Why the worker's solves stopped (it failed: they run on the main thread since), or null. */
  workerFailure: string | null;
}

const poseArray = (p: Pose) => [...p.position, ...p.orientation];

export class PixelRadiometry {
  private readonly store: RadiometryStoreHandle;
  private box: BoxDownsamplePass;
  private readonly solveResponse: boolean;
  /** The solve's prior on this thread, fitted on first use (an OpenCV fit: not while the worker solves). */
  private priorHere: ResponseModelData | null = null;
  /** The worker's copy of the store, while solves run there. */
  private remote: { worker: CoreWorker; store: number } | null = null;
  /** A solve on its way from the worker, and its answer once it came (applied by applyArrived). */
  private inFlight: Promise<void> | null = null;
  private arrived: { solution: RadiometrySolution; options: RadiometryOptionsData } | null = null;
  /** Solves asked of the worker, and those whose answer was applied (or lost with the worker): request k is done once answered >= k. */
  private requested = 0;
  private answered = 0;
  /** Exposure (relative seconds) of every image in the last solve, in the session's scale. */
  private readonly exposures = new Map<number, number>();
  /** Added to each solve's log exposures to keep the session's scale. */
  private gaugeOffset = 0;
  private addedSinceSolve = 0;
  /** The response in use (null: sRGB until the first solve); replaced only when solved. */
  private response: CameraResponse | null = null;
  /** Images added or removed since the last solve. */
  private changed = false;
  private lastEstimate: { seconds: number; at: number } | null = null;
  readonly state: RadiometryState = { solves: 0, lastSolve: null, images: 0, message: '', solvesOn: 'main', workerFailure: null };
  private readonly knownInverse: ResponseTableData | null;

  constructor(
    gpu: GpuContext,
    private readonly core: LumicapCoreModule,
    known: CameraResponse | null,
    private readonly prior: ResponseModelData | null,
    resolveCalibrated = false,
    worker: CoreWorker | null = null,
  ) {
    this.store = new core.RadiometryStore();
    this.box = new BoxDownsamplePass(gpu);
    // A response the source gives is used as is (its model fit only weighs the solve), and
    // so is a calibrated prior (unless asked to re-solve it:
    // CaptureOptions.resolveCalibratedResponse); else the response is solved, sRGB as the
    // prior fixing its exponent and scale.
    this.knownInverse = known ? inverseResponseChannels(known) : null;
    this.solveResponse = known === null && (prior === null || resolveCalibrated);
    if (worker && !worker.failure) {
      this.remote = { worker, store: worker.newRadiometryStore() };
      this.state.solvesOn = 'worker';
    }
    if (known) this.response = known;
    else if (prior && !this.solveResponse) {
      const table = core.responseInverseTable(prior);
      if (typeof table !== 'string') this.response = { kind: 'table', inverse: table };
    }
  }

  /** The thumbnail of a texture of w x h (flipped: rows bottom-up), and its intrinsics scale. */
  thumbnail(texture: WebGLTexture, width: number, height: number, flipped: boolean): Thumbnail {
    return this.box.run(texture, width, height, Math.max(1, Math.floor(width / THUMBNAIL_WIDTH)), flipped);
  }

  private static intrinsicsOf(k: Frame['intrinsics'], t: Thumbnail): number[] {
    return [k.fx / t.factor, k.fy / t.factor, k.cx / t.factor, k.cy / t.factor, t.width, t.height];
  }

  /** The solve's prior (as the worker fits it: the source's response, the calibration, or sRGB). */
  private priorOnThisThread(): ResponseModelData {
    this.priorHere ??= solvePrior(this.core, this.knownInverse, this.prior);
    return this.priorHere;
  }

  /** A kept image into the store (from its stored texture, rows top-down), and into the worker's copy. */
  addKept(image: StoredImage): void {
    const t = this.thumbnail(image.texture, image.intrinsics.width, image.intrinsics.height, false);
    const pose = poseArray(image.worldFromCamera);
    const intrinsics = PixelRadiometry.intrinsicsOf(image.intrinsics, t);
    const problem = this.store.addImage(image.imageId, pose, intrinsics, t.rgb, t.width, t.height, 0, image.probe);
    if (problem) {
      this.state.message = `image ${image.imageId} not used for radiometry: ${problem}`;
    } else {
      this.addedSinceSolve++;
      this.changed = true;
      // The same checks run there: what this store took, the worker's takes.
      this.remote?.worker.radiometryAdd(this.remote.store, { id: image.imageId, pose, intrinsics, rgb: t.rgb.slice(), width: t.width, height: t.height, group: image.probe }).catch((e: Error) => this.workerFailed(e));
    }
    this.state.images = this.store.imageCount();
  }

  remove(imageId: number): void {
    if (this.store.removeImage(imageId)) this.remote?.worker.radiometryRemove(this.remote.store, imageId).catch((e: Error) => this.workerFailed(e));
    this.exposures.delete(imageId);
    this.changed = true;
    this.state.images = this.store.imageCount();
  }

  /** The worker is gone: solves run on this thread from now on (its store holds every image). */
  private workerFailed(e: Error): void {
    if (!this.remote) return;
    this.remote = null;
    this.inFlight = null;
    this.arrived = null;
    this.answered = this.requested;
    this.state.solvesOn = 'main';
    this.state.workerFailure = `${e.message}: radiometry solves run on the main thread`;
    this.state.message = this.state.workerFailure;
    // Whatever the lost solve covered is solved again at the next chance.
    this.changed = true;
  }

  /** Whether the store changed since the last solve (a new solve would find something new). */
  get stale(): boolean {
    return this.changed;
  }

  /** Whether frames can be estimated yet (after a solve). */
  get canEstimate(): boolean {
    return this.state.solves > 0;
  }

  /** A frame's exposure (relative seconds, the session's scale) against the last solve, or null. */
  estimate(frame: Frame, source: { texture: WebGLTexture; width: number; height: number; flipped: boolean }, group: number): number | null {
    if (this.state.solves === 0) return null;
    const t = this.thumbnail(source.texture, source.width, source.height, source.flipped);
    const e = this.store.estimateExposure(poseArray(frame.worldFromCamera), PixelRadiometry.intrinsicsOf(frame.intrinsics, t), t.rgb, t.width, t.height, group);
    const now = frame.timestampSeconds;
    if (e.ok) {
      this.lastEstimate = { seconds: Math.exp(e.logExposure + this.gaugeOffset), at: now };
      return this.lastEstimate.seconds;
    }
    // No solved image overlaps this view yet: auto-exposure moves slowly, so the last
    // estimate holds for a moment (else the frame's exposure is unknown).
    const last = this.lastEstimate;
    return last && now - last.at >= 0 && now - last.at <= ESTIMATE_HOLD_SECONDS ? last.seconds : null;
  }

  /** Whether enough was kept since the last solve that one is worth it now. */
  get solveDue(): boolean {
    return this.addedSinceSolve >= solveAfterNewImages(this.store.imageCount());
  }

  /** Whether solves run in the worker (their answers come on a later frame). */
  get solvesInWorker(): boolean {
    return this.remote !== null;
  }

  /** Whether a solve was asked of the worker and its answer not applied yet. */
  get solving(): boolean {
    return this.inFlight !== null || this.arrived !== null;
  }

  /** The latest solve asked of the worker (0: none yet); `isAnswered` says when it has been applied. */
  get latestRequest(): number {
    return this.requested;
  }

  /** Whether request `k` (latestRequest when it was made) has been applied, or was lost with the worker. */
  isAnswered(k: number): boolean {
    return this.answered >= k;
  }

  /** Whether a worker's answer is here, to be applied by applyArrived. */
  get hasArrived(): boolean {
    return this.arrived !== null;
  }

  /**
   * Solves every stored image's exposure (and the response): on this thread at once
   * (returns whether it solved: false when it failed, and the previous estimates stay), or
   * asked of the worker (returns false; applyArrived applies its answer). The session's
   * scale is kept: the new solve's log exposures are shifted by the median difference to
   * the previous ones on shared images.
   */
  solve(): boolean {
    if (this.remote && (this.inFlight || this.arrived)) return false; // one at a time: still stale after it
    this.addedSinceSolve = 0;
    this.changed = false;
    if (this.store.imageCount() < 2) return false;
    const options = { solveResponse: this.solveResponse };
    if (this.remote) {
      const remote = this.remote;
      this.requested++;
      this.inFlight = remote.worker
        .radiometrySolve(remote.store, { options, prior: this.prior, knownInverse: this.knownInverse })
        .then((reply) => {
          if (this.remote !== remote) return;
          this.inFlight = null;
          this.arrived = reply;
        })
        .catch((e: Error) => this.workerFailed(e));
      return false;
    }
    return this.apply(this.store.solve({ ...options, prior: this.priorOnThisThread() }));
  }

  /** Waits for the worker's answer in flight, if any (then applyArrived applies it). */
  async settle(): Promise<void> {
    await this.inFlight;
  }

  /** The worker's answer, adopted by this thread's store and applied; false when none came or the solve failed. */
  applyArrived(): boolean {
    const a = this.arrived;
    if (!a) return false;
    this.arrived = null;
    this.answered++;
    this.store.adopt(a.solution, a.options);
    return this.apply(a.solution);
  }

  private apply(r: RadiometrySolution): boolean {
    this.state.lastSolve = r;
    this.state.message = r.message;
    if (!r.ok) return false;
    const shifts: number[] = [];
    r.ids.forEach((id, k) => {
      const before = this.exposures.get(id);
      if (before !== undefined) shifts.push(Math.log(before) - r.logExposures[k]!);
    });
    shifts.sort((a, b) => a - b);
    this.gaugeOffset = shifts.length > 0 ? shifts[Math.floor(shifts.length / 2)]! : 0;
    this.exposures.clear();
    r.ids.forEach((id, k) => this.exposures.set(id, Math.exp(r.logExposures[k]! + this.gaugeOffset)));
    if (this.solveResponse) {
      const table = this.core.responseInverseTable(r.response);
      if (typeof table !== 'string') this.response = { kind: 'table', inverse: table };
    }
    this.state.solves++;
    return true;
  }

  /** The last solve's exposure of an image (relative seconds), if it was in it. */
  exposureOf(imageId: number): number | undefined {
    return this.exposures.get(imageId);
  }

  /** The response in use: the known one, the held calibration, or the last solve's (null before it: sRGB). */
  get cameraResponse(): CameraResponse | null {
    return this.response;
  }

  /** Ids and natural-log exposures of the last solve (the scheduler keeps them). */
  logExposures(): { ids: number[]; logExposures: number[] } {
    const ids = [...this.exposures.keys()];
    return { ids, logExposures: ids.map((id) => Math.log(this.exposures.get(id)!)) };
  }

  /** After a lost context: the thumbnails live in the core and survive; the GPU pass is made again. */
  restoreGpu(gpu: GpuContext): void {
    this.box = new BoxDownsamplePass(gpu);
  }

  dispose(): void {
    if (this.remote) this.remote.worker.radiometryDispose(this.remote.store);
    this.remote = null;
    this.store.delete();
    this.box.dispose();
  }
}
