// One capture session per source (replay, synthetic, live AR alike), thesis 4.3-4.5:
//   every frame -> the core's scheduler (probe, cone, keep?, replaced?, build due?)
//               -> the method (CaptureStrategy: HDR stores kept images, SDR projects)
//               -> one frame's share of the build queue (builds, then their IBL)
// The probe store holds the maps, their CPU copies and the memory budget. A build's
// extraction fills what the probe has not seen (holeFill.ts) from its previous map and
// the session's other probes (neighbours()), so a map covers the whole sphere.
//
// Memory per probe at face size 128: radiance cube RGBA16F with mips 1.05 MB, its
// prefiltered specular cube (6 levels) 1.05 MB and SH9 (counted through PostBuildWork),
// the method's data (see hdrCapture.ts, sdrCapture.ts). Over the budget, the least
// recently used probe loses its kept images first (its built map stays); radiance maps
// go only when no images are left to drop.
import { CoreScheduler, type FrameDecision, type SchedulerFrame } from '../core/captureScheduler';
import type { LumicapCoreModule } from '../core/lumicap_core';
import type { OtherData } from '../gpu/passes/extractRadiance';
import type { PlatformEstimate } from '../gpu/passes/fillPriorInput';
import { MAX_SHARED_NEIGHBOURS } from '../gpu/passes/extractRadiance';
import type { GpuContext } from '../gpu/gpuContext';
import type { LayeredTarget } from '../gpu/targets';
import type { Frame, SourceCapabilities } from '../sources/frame';
import type { CameraResponse } from '../sources/sessionSchema';
import { CoreWorker } from '../core/coreWorker';
import { BuildQueue, type PostBuildWork } from './buildQueue';
import { type CaptureOptions, resolveCaptureOptions } from './captureOptions';
import { applyClippedPatch, carryClippedSources } from './clippedSources';
import { MAX_EXTRACTION_WAIT_FRAMES } from './extractionReadback';
import type { FillMethod } from './holeFill';
import type { CaptureStrategy } from './captureStrategy';
import { DriftCorrection, type DriftStats, type DriftTraceEvent, REBUILD_AFTER_DEGREES } from './driftCorrection';
import { angleBetweenDegrees } from './driftFilter';
import { MAX_SHARE_DISTANCE_METRES, farFieldWeight, neighbourWeight } from './farField';
import { HdrCapture } from './hdrCapture';
import { ImageStore, type StoredImage } from './imageStore';
import { createInverseResponseTexture, updateInverseResponseTexture } from './inverseResponseTexture';
import { PixelRadiometry } from './pixelRadiometry';
import { PlatformLightEstimate } from './platformEstimate';
import { type MainLightOutcome, type PlatformMainLight, describeMainLight, placePlatformMainLight } from './platformMainLight';
import { type ProbeMaps, ProbeStore } from './probeStore';
import { SdrCapture } from './sdrCapture';

/** The layer above's part in a build: its dependent work, its bytes, and map drops. */
export interface ProbeDependents extends PostBuildWork {
  /** GPU bytes held for a probe (its lighting), counted in the budget. */
  bytes(probe: number): number;
  /** The probe's map went over the budget: free what depends on it. */
  dropped(probe: number): void;
  /** A map came back after a lost context: recompute what depends on it now. */
  restored(probe: number, radiance: LayeredTarget): void;
}

/** A capture as a page reload keeps it (persistentState / restorePersisted). */
export interface PersistedCapture {
  mode: 'hdr' | 'sdr';
  faceSize: number;
  /** The core scheduler's serialized state. */
  core: Uint8Array;
  /** Built maps: six float RGBA faces each (radiance, coverage). */
  maps: Array<{ probe: number; builds: number; faces: Float32Array[] }>;
  frameExposure: number;
  /** CPU copies made by the capture when this was taken (changes with every build and refill). */
  copies: number;
}

/** A probe is rebuilt for moved images at most this often (session seconds); finishPendingWork rebuilds every one. */
export const STALE_REBUILD_SECONDS = 5;

export interface CompletedBuild {
  probe: number;
  images: number;
  /** CPU time from the build's start to its extraction being submitted (GPU time: the bench). */
  milliseconds: number;
}

export class CaptureSession {
  readonly options: CaptureOptions;
  readonly scheduler: CoreScheduler;
  /** Builds finished, in order, for the UI and tests. */
  readonly completedBuilds: CompletedBuild[] = [];
  // GPU resources: made again by restoreGpu() after a lost WebGL context.
  private gpu: GpuContext;
  private images: ImageStore;
  private inverseResponse!: WebGLTexture;
  private strategy!: CaptureStrategy;
  private readonly probes: ProbeStore;
  private readonly queue: BuildQueue;
  private readonly schedulerFrame: SchedulerFrame = {
    timestampSeconds: 0, imageId: 0, position: [0, 0, 0], orientation: [0, 0, 0, 1],
    intrinsics: { fx: 1, fy: 1, cx: 0, cy: 0, width: 1, height: 1 }, exposure: { seconds: 0, iso: 0, source: 'unknown' }, canSetExposure: false,
  };
  private clock = 0;
  private buildStarted = 0;
  private buildImages = 0;
  /** The images of the build in progress (the drift filter's new map version is made from them). */
  private buildImageList: readonly StoredImage[] = [];
  /** Exposure and response from the pixels, made on the first frame without an exposure time. */
  private radiometry: PixelRadiometry | null = null;
  private lastProbe = 0;
  /** The last frame's exposure for rendering: its own, its estimate, or 1 (relative radiance). */
  private frameExposure = 1;
  /** WebXR light estimation (live AR) in the capture's space: the holes' prior and the main light, per options.platformEstimate. */
  private readonly platform: PlatformLightEstimate;
  /** What each probe's last build did with the platform's main light (the overlay, tests). */
  private readonly mainLights = new Map<number, MainLightOutcome>();
  /** The latest build's main-light outcome (the overlay), null before one with a main light. */
  private lastMainLight: MainLightOutcome | null = null;
  /**
   * Probes whose maps should take other probes' newer data: after a build, the probes that
   * share its map are refilled (extraction only, their own map as the previous map),
   * after the core's due builds, inside the same time slicing.
   */
  private readonly refills = new Set<number>();
  private refilling = false;
  private refillCount = 0;
  /** Where the object stands (world x, z, metres): the probes nearest it are evicted last. */
  private focus: readonly [number, number] | null = null;
  /** The pose-drift correction (HDR with options.driftCorrection). */
  private drift: DriftCorrection | null = null;
  /** The core's worker (HDR with the drift correction or the radiometry solves there), started on its first request. */
  private readonly worker: CoreWorker | null = null;
  /** The probe whose build waits for a radiometry solve from the worker, and that solve (it waits for one only). */
  private solveWaitedFor: { probe: number; request: number } | null = null;
  /** When each probe was last rebuilt for moved images (session seconds): at most one such rebuild per STALE_REBUILD_SECONDS. */
  private readonly staleBuiltAt = new Map<number, number>();
  private sessionSeconds = 0;
  /**
   * Inside finishPendingWork: every stale probe is due, not only those past their interval,
   * and so is every built probe whose kept images changed since its build.
   */
  private finishing = false;
  /** Each probe's images at its last build (ids in plan order), what finishPendingWork compares the kept images with. */
  private readonly builtImageIds = new Map<number, number[]>();
  /** Each built probe's map version in the drift filter (a new one per build: its bias is estimated). */
  private readonly mapVersions = new Map<number, number>();
  /** The build extracted and waiting for its read-back (BuildQueue), null otherwise. */
  private extracted: { probe: number; radiance: LayeredTarget } | null = null;
  /** CPU time from the extracted build's start to its extraction (ms). */
  private extractedMs = 0;
  /**
   * The longest one extraction step took (ms; the bench's deferred vs sync comparison):
   * 'extract' the passes and the read's request, 'finish' the read-back's collection,
   * the clipped-source estimate and its upload; and the steps done (a frame whose count
   * grew did extraction work).
   */
  private readonly extractionStepMs = { extract: 0, finish: 0 };
  private extractionStepCount = 0;

  constructor(
    gpu: GpuContext,
    private readonly core: LumicapCoreModule,
    private readonly response: CameraResponse | null,
    options: Partial<CaptureOptions> = {},
    private readonly dependents: ProbeDependents | null = null,
  ) {
    this.options = resolveCaptureOptions(options);
    this.gpu = gpu;
    this.scheduler = new CoreScheduler(core, this.options.scheduler);
    this.images = new ImageStore(gpu.gl, this.options.imageMaxWidth);
    this.platform = new PlatformLightEstimate(gpu);
    this.probes = new ProbeStore(gpu.gl, this.options.faceSize);
    this.probes.readback = this.options.cpuCopyReadback;
    const radiometryInWorker = this.options.radiometry === 'pixels' && this.options.radiometryThread === 'worker';
    if (this.options.mode === 'hdr' && (this.options.driftCorrection || radiometryInWorker)) this.worker = new CoreWorker();
    if (this.options.mode === 'hdr' && this.options.driftCorrection) this.drift = new DriftCorrection(gpu, this.worker!, (d) => farFieldWeight(d, this.scheduler.config.captureRadiusMetres), this.options.falloffFraction, this.options.driftModel);
    this.createMethod();
    this.queue = new BuildQueue(
      {
        pendingBuilds: () => {
          const due = this.scheduler.pendingBuilds();
          const more = [...this.refills, ...this.staleDue(), ...this.changedDue()];
          return [...due, ...more.filter((p, i) => !due.includes(p) && more.indexOf(p) === i)];
        },
        begin: (probe, mayWait) => this.beginBuild(probe, mayWait),
        step: (n) => this.strategy.stepBuild(n),
        extract: () => this.extractBuild(),
        extractionReady: (frames) => this.extractionReady(frames),
        finish: () => this.finishBuild(),
        settle: () => this.enforceBudget(),
        completed: (probe) => {
          this.probes.saveCpuCopy(probe);
          this.enforceBudget(); // the new lighting counts now
        },
      },
      dependents,
      this.options.buildImagesPerFrame,
    );
  }

  private createMethod(): void {
    this.inverseResponse = createInverseResponseTexture(this.gpu.gl, this.response);
    this.strategy =
      this.options.mode === 'hdr'
        ? new HdrCapture(this.gpu, this.images, this.inverseResponse, this.options, this.scheduler.config.captureRadiusMetres, this.core)
        : new SdrCapture(this.gpu, this.images, this.inverseResponse, this.options);
  }

  /**
   * After a lost WebGL context is restored: every GPU resource is made again, and each
   * built probe's map comes back from its CPU copy (its dependents recomputed). The core's
   * state is in wasm memory and survives; the kept images were GPU textures and are gone.
   * With a hole fill the core forgets them, so the cones refill and a rebuild blends the
   * restored map in where new images are missing; with the thesis's flat fill a rebuild
   * from fewer images than the core plans is refused (the built map stays). A build in
   * flight starts over.
   */
  restoreGpu(gpu: GpuContext): void {
    this.gpu = gpu;
    this.queue.reset();
    this.extracted = null; // its read-back died with the context
    this.images = new ImageStore(gpu.gl, this.options.imageMaxWidth);
    if (this.options.fill !== 'ambient') for (let p = 0; p < this.scheduler.probeCount(); p++) for (const id of this.scheduler.forgetImages(p)) this.radiometry?.remove(id);
    this.createMethod();
    this.drift?.restoreGpu(gpu);
    this.radiometry?.restoreGpu(gpu);
    this.platform.restoreGpu(gpu);
    if (this.radiometry) updateInverseResponseTexture(gpu.gl, this.inverseResponse, this.cameraResponse);
    for (const probe of this.probes.restoreGpu(gpu.gl)) this.dependents?.restored(probe, this.probes.get(probe)!.radiance!);
  }

  get savedProbeCount(): number {
    return this.probes.savedProbeCount;
  }

  /** CPU copies of maps made so far (each build and refill ends with one). */
  get cpuCopiesMade(): number {
    return this.probes.copiesMade;
  }

  /**
   * What a page reload needs to carry this capture on (app/captureStore.ts keeps it): the
   * core's state (probes, cones, plans) and each built map's CPU copy. Not kept: the
   * images (GPU textures), and the self-calibration's thumbnails, so after a restore the
   * cones refill and a session without exposure times solves its gauge afresh.
   */
  persistentState(): PersistedCapture {
    return { mode: this.options.mode, faceSize: this.options.faceSize, core: this.scheduler.serialize(), maps: this.probes.savedCopies(), frameExposure: this.frameExposure, copies: this.probes.copiesMade };
  }

  /**
   * Takes a capture kept from an earlier page (the same source and options): the core's
   * state, then every kept map on the GPU with its dependents (IBL) recomputed; the core
   * forgets the images it planned, which do not exist here. Throws (changing nothing) when
   * the state does not fit these options or the core refuses it. Returns the probes restored.
   */
  restorePersisted(saved: PersistedCapture): number[] {
    if (saved.mode !== this.options.mode || saved.faceSize !== this.options.faceSize) throw new Error(`kept for ${saved.mode} at ${saved.faceSize} px, this capture is ${this.options.mode} at ${this.options.faceSize} px`);
    if (this.completedBuilds.length > 0 || this.probes.built().length > 0) throw new Error('this capture has already built probes');
    for (const m of saved.maps) {
      if (m.faces.length !== 6 || m.faces.some((f) => f.length !== saved.faceSize * saved.faceSize * 4)) throw new Error(`probe ${m.probe}'s kept map is not six ${saved.faceSize}-texel faces`);
    }
    this.scheduler.restore(saved.core);
    for (let p = 0; p < this.scheduler.probeCount(); p++) this.scheduler.forgetImages(p);
    this.frameExposure = saved.frameExposure;
    const restored: number[] = [];
    for (const m of saved.maps) {
      if (m.probe < 0 || m.probe >= this.scheduler.probeCount()) continue;
      const target = this.probes.adoptSaved(m.probe, m.builds, m.faces, this.clock);
      // A kept map's images are unknown to this session: a version without them (no registration against it is trusted).
      if (this.drift) this.mapVersions.set(m.probe, this.drift.newMapVersion(m.probe, 0, []));
      this.dependents?.restored(m.probe, target);
      restored.push(m.probe);
    }
    this.enforceBudget();
    return restored;
  }
  /** Keep CPU copies of built maps (default), so a lost context loses no probe. */
  set keepCpuCopies(on: boolean) {
    this.probes.keepCpuCopies = on;
  }

  get buildInProgress(): number | null {
    return this.queue.inProgress;
  }

  probeMaps(probe: number): ProbeMaps | undefined {
    return this.probes.get(probe);
  }

  builtProbes(): ProbeMaps[] {
    return this.probes.built();
  }

  /** One frame through the core and the GPU capture; also advances the build queue. */
  onFrame(frame: Frame, capabilities: SourceCapabilities): FrameDecision {
    this.clock++;
    this.sessionSeconds = frame.timestampSeconds;
    this.probes.poll();
    this.pollDrift();
    this.pollRadiometry();
    // The drift correction's current estimate applies to the frame from here on (the
    // core's cone, the kept image); the tracker's orientation stays with the image.
    const reported = frame.worldFromCamera.orientation;
    this.drift?.filter.startAt(frame.timestampSeconds);
    if (this.drift) frame = { ...frame, worldFromCamera: { position: frame.worldFromCamera.position, orientation: this.drift.orientationFor(reported, frame.timestampSeconds) } };
    const s = this.schedulerFrame;
    s.timestampSeconds = frame.timestampSeconds;
    s.imageId = frame.index;
    s.position = frame.worldFromCamera.position;
    s.orientation = frame.worldFromCamera.orientation;
    s.intrinsics = frame.intrinsics;
    s.exposure = frame.exposure;
    s.canSetExposure = capabilities.canSetExposure;
    const estimated = this.estimateExposure(frame);
    if (estimated !== null) s.exposure = { seconds: estimated, iso: 0, source: 'estimated' };
    const d = this.scheduler.onFrame(s);
    if (d.status !== 0) return d;
    this.lastProbe = d.probe;
    if (d.probe >= 0) this.probes.entry(d.probe, this.clock).lastUsed = this.clock;
    if (d.replacedImageId >= 0) this.releaseImage(d.replacedImageId);
    this.strategy.onDecision(frame, d);
    const kept = d.keep ? this.images.get(frame.index) : undefined;
    if (kept) kept.reportedOrientation = [...reported];
    if (kept && this.radiometry) {
      if (estimated !== null) kept.exposureSeconds = estimated;
      this.radiometry.addKept(kept);
      if (this.radiometry.solveDue && this.queue.inProgress === null && !this.radiometry.solving) this.solveRadiometry();
    }
    this.enforceBudget();
    if (kept && this.drift) this.registerKept(kept);
    this.queue.advance();
    return d;
  }

  /**
   * A kept image registered against its probe's map as it is now, or (its probe not built
   * yet) the nearest built probe's within sharing distance: under the distant-light
   * assumption the projection makes, any map shows the same directions (the far-field
   * sharing's parallax risk; a poor match is refused). Registered to the map it helped
   * build, an image mostly finds itself, so one kept before any map keeps the filter's.
   * (Choosing instead, among the 4 nearest, the map whose own images cover most of the
   * view registered more images but left the mean error of the eval's auto scenes where
   * it was, 0.203 against 0.204 degrees: not kept.)
   */
  private registerKept(kept: StoredImage): void {
    const site = this.scheduler.probeInfo(kept.probe);
    const candidates = [kept.probe, ...(site ? this.sharingProbes(kept.probe).map((n) => n.probe) : [])];
    const probe = candidates.find((p) => this.probes.get(p)?.radiance && this.mapVersions.has(p));
    if (probe === undefined) return;
    this.drift!.request(kept, this.probes.get(probe)!.radiance!, this.mapVersions.get(probe)!, this.inverseResponse);
  }

  /** Applies the registrations that came back; probes whose images moved far enough become due a rebuild. */
  private pollDrift(): void {
    if (this.drift?.poll((id) => this.images.get(id), () => this.images.all())) this.markMoved();
  }

  /** Probes whose images moved by more than REBUILD_AFTER_DEGREES since they were last accumulated are due a rebuild. */
  private markMoved(): void {
    for (const img of this.images.all()) {
      if (img.builtOrientation && angleBetweenDegrees(img.builtOrientation, img.worldFromCamera.orientation) > REBUILD_AFTER_DEGREES && this.probes.get(img.probe)?.radiance) this.drift!.markStale(img.probe);
    }
  }

  /** Stale probes due a rebuild now: at most one per probe per STALE_REBUILD_SECONDS of session time. */
  private staleDue(): number[] {
    if (!this.drift) return [];
    return [...this.drift.stale].filter((p) => this.finishing || this.sessionSeconds - (this.staleBuiltAt.get(p) ?? Number.NEGATIVE_INFINITY) >= STALE_REBUILD_SECONDS);
  }

  /**
   * At the session's end (finishPendingWork), the built probes whose kept images are not
   * those of their last build: the scheduler's rules leave images kept since then out of
   * the map until enough cones are new, and a session that ends there would lose them.
   */
  private changedDue(): number[] {
    if (!this.finishing) return [];
    const due: number[] = [];
    for (const [probe, built] of this.builtImageIds) {
      const now = this.keptImages(probe).map((img) => img.imageId);
      if (now.length > 0 && (now.length !== built.length || now.some((id, i) => id !== built[i]))) due.push(probe);
    }
    return due;
  }

  /** The probe's planned images that are still held (a lost context or a restored state leaves some of them out). */
  private keptImages(probe: number): StoredImage[] {
    return this.scheduler.buildPlan(probe).map((p) => this.images.get(p.imageId)).filter((img): img is StoredImage => img !== undefined);
  }

  /**
   * Waits for every registration in flight and applies it (the eval and tests call this
   * after each frame, so their results do not depend on the worker's timing).
   */
  async settleDrift(): Promise<void> {
    if (!this.drift) return;
    if (await this.drift.settle((id) => this.images.get(id), () => this.images.all())) this.markMoved();
  }

  /** The drift correction's trace (driftCorrection.ts's DriftTraceEvent), empty when off. */
  get driftTrace(): readonly DriftTraceEvent[] {
    return this.drift?.trace ?? [];
  }

  /** The drift correction's figures (null when off): registrations, refusals, the filter's offset now, a worker failure. */
  get driftState(): (DriftStats & { offsetDegrees: [number, number, number]; pending: number }) | null {
    if (!this.drift) return null;
    return { ...this.drift.stats, offsetDegrees: this.drift.offsetDegreesAt(this.sessionSeconds), pending: this.drift.pendingCount };
  }

  /** The kept images' orientations: the tracker's and the one the builds use (the eval's orientation errors). */
  keptOrientations(): Array<{ imageId: number; probe: number; reported: readonly number[]; used: readonly number[]; registration: string }> {
    return this.images.all().map((img) => ({ imageId: img.imageId, probe: img.probe, reported: img.reportedOrientation, used: [...img.worldFromCamera.orientation], registration: img.registration }));
  }

  /** Makes the drift correction's worker throw (tests of the failure path). */
  crashDriftWorkerForTest(): Promise<unknown> {
    return this.worker ? this.worker.crashForTest().catch((e: Error) => e.message) : Promise.resolve('no worker');
  }

  /**
   * A frame without an exposure time (a phone): its exposure estimated from the pixels
   * against the last radiometry solve (null before one, or with radiometry 'none'). Frames
   * with exposure times are used as they come (the metadata path is unchanged).
   */
  private estimateExposure(frame: Frame): number | null {
    const measured = frame.exposure.source !== 'unknown' && frame.exposure.seconds > 0;
    if (measured) {
      this.frameExposure = frame.exposure.seconds;
      return null;
    }
    this.frameExposure = 1;
    if (this.options.mode !== 'hdr' || this.options.radiometry !== 'pixels') return null;
    if (!this.radiometry) {
      const worker = this.options.radiometryThread === 'worker' ? this.worker : null;
      this.radiometry = new PixelRadiometry(this.gpu, this.core, this.response, this.options.responsePrior, this.options.resolveCalibratedResponse, worker);
      updateInverseResponseTexture(this.gpu.gl, this.inverseResponse, this.cameraResponse);
    }
    if (!this.radiometry.canEstimate) return null;
    const t = this.radiometry.estimate(frame, this.images.frameTexture(frame), this.lastProbe);
    if (t !== null) this.frameExposure = t;
    return t;
  }

  /**
   * Exposures and the response from every kept image, into the accumulation's inputs and
   * the core's state: now (radiometryThread 'main'), or asked of the worker and applied by
   * pollRadiometry when its answer has come.
   */
  private solveRadiometry(): void {
    const r = this.radiometry!;
    const response = r.cameraResponse;
    if (r.solve()) this.applyRadiometry(response);
  }

  /**
   * The worker's solve, applied when it has come and no build is in progress (a build's
   * images keep the exposures it began with).
   */
  private pollRadiometry(): void {
    const r = this.radiometry;
    if (!r?.hasArrived || this.queue.inProgress !== null) return;
    const response = r.cameraResponse;
    if (r.applyArrived()) this.applyRadiometry(response);
  }

  /**
   * Waits for the worker's solve in flight and applies it if no build is in progress (the
   * eval and tests call this after each frame, so their results do not depend on the
   * worker's timing). With `solveIfStale`, first asks for a solve of the images kept
   * since the last (before finishPendingWork, whose builds cannot wait for one).
   */
  async settleRadiometry(solveIfStale = false): Promise<void> {
    const r = this.radiometry;
    if (!r?.solvesInWorker) return;
    if (solveIfStale && r.stale && !r.solving && this.queue.inProgress === null) this.solveRadiometry();
    await r.settle();
    this.pollRadiometry();
  }

  /** A solve's exposures into the images and the scheduler, and its response into the texture (when it changed from `before`). */
  private applyRadiometry(before: CameraResponse | null): void {
    const r = this.radiometry!;
    if (r.cameraResponse !== before) updateInverseResponseTexture(this.gpu.gl, this.inverseResponse, this.cameraResponse);
    const { ids, logExposures } = r.logExposures();
    for (const id of ids) {
      const img = this.images.get(id);
      if (img) img.exposureSeconds = r.exposureOf(id)!;
    }
    this.scheduler.setEstimatedExposures(ids, logExposures);
  }

  private releaseImage(imageId: number): void {
    this.images.release(imageId);
    this.radiometry?.remove(imageId);
  }

  /** The response the capture uses now: the source's, the self-calibrated one, or null (sRGB). */
  get cameraResponse(): CameraResponse | null {
    return this.radiometry?.cameraResponse ?? this.response;
  }

  /** The last frame's exposure: its own, estimated from the pixels, or 1 (relative radiance). */
  get frameExposureSeconds(): number {
    return this.frameExposure;
  }

  /** The self-calibration's state (solves, the last solution), or null when it is not running. */
  get radiometryState() {
    return this.radiometry?.state ?? null;
  }

  /** Runs the build queue's share of one frame; true when a build finished now. */
  advanceBuild(imageBudget = this.options.buildImagesPerFrame): boolean {
    return this.queue.advance(imageBudget);
  }

  /** Builds a probe completely, now, its IBL included (tests, eval, the debug view). */
  buildNow(probe: number): void {
    this.queue.buildNow(probe);
    this.probes.flushCpuCopies();
  }

  /**
   * What the probe's map would be from its kept images with another fill (the eval's fill
   * rows, tests): a whole build into `output` (a cube of the face size), without its
   * previous map, the probe's own map and state untouched. Only between builds.
   */
  previewFill(probe: number, fill: FillMethod, output: LayeredTarget): void {
    if (this.queue.inProgress !== null) throw new Error(`previewFill(${probe}) while probe ${this.queue.inProgress} is being built`);
    const images = this.keptImages(probe);
    this.strategy.beginBuild(probe, images);
    this.strategy.stepBuild(Number.MAX_SAFE_INTEGER);
    this.strategy.extract(probe, output, { previous: null, neighbours: this.neighbours(probe), platform: this.platformPrior }, fill);
    this.strategy.completeExtraction();
  }

  /**
   * Runs every due build and its IBL to completion now (end of a session, eval): every
   * probe whose images moved, and every built probe with images kept since its build, is
   * rebuilt, so the final maps hold every kept image.
   */
  finishPendingWork(): void {
    this.finishing = true;
    try {
      this.queue.finishPending();
    } finally {
      this.finishing = false;
    }
    this.probes.flushCpuCopies();
  }

  /**
   * Finishes, now, the work already on its way: a build waiting for its read-back, the IBL
   * in flight and the CPU copies (the end of a replay: no frame comes after it to run
   * them). Starts no new build.
   */
  finishInFlightWork(): void {
    this.queue.finishInFlight();
    this.probes.flushCpuCopies();
  }

  /** Waits for the CPU copies in flight (tests, before a deliberate context loss). */
  flushCpuCopies(): void {
    this.probes.flushCpuCopies();
  }

  /** Map copies' timing so far (ms; the bench's sync vs async comparison): the longest one frame spent on them, by step, and the steps done. */
  get cpuCopyTiming(): { longestMs: number; longestStepMs: { request: number; read: number; convert: number }; steps: number } {
    return { longestMs: this.probes.longestCopyMs, longestStepMs: { ...this.probes.longestCopyStepMs }, steps: this.probes.copySteps };
  }

  /** The extraction's timing so far (ms; longest 'extract' and 'finish' step), its steps, and its deferred reads (collected, of which waited for the GPU). */
  get extractionTiming(): { longestStepMs: { extract: number; finish: number }; steps: number; reads: { collected: number; waited: number } } {
    return { longestStepMs: { ...this.extractionStepMs }, steps: this.extractionStepCount, reads: { ...this.strategy.extractionReads } };
  }

  /** Map-copy steps done so far (the bench's per-frame recorder; no object per call). */
  get cpuCopySteps(): number {
    return this.probes.copySteps;
  }

  /** Extraction steps done so far (the bench's per-frame recorder: a frame whose count grew did extraction work). */
  get extractionSteps(): number {
    return this.extractionStepCount;
  }

  private noteExtractionStep(step: 'extract' | 'finish', ms: number): void {
    this.extractionStepCount++;
    this.extractionStepMs[step] = Math.max(this.extractionStepMs[step], ms);
  }

  /** The probe whose map is being built (accumulation, over several frames), and the one whose IBL is being processed. */
  get work(): { building: number | null; processingIbl: number | null } {
    return { building: this.queue.inProgress, processingIbl: this.queue.postInFlight };
  }

  /** CPU copies still on their way from the GPU (collected by onFrame). */
  get pendingCpuCopies(): number {
    return this.probes.pendingCopyCount;
  }

  private beginBuild(probe: number, mayWait: boolean): boolean | 'wait' {
    const refill = this.refills.has(probe) && !this.scheduler.probeInfo(probe)?.needsBuild;
    if (mayWait && !refill && this.radiometryWait(probe)) return 'wait';
    this.solveWaitedFor = null;
    this.buildStarted = performance.now();
    // A refill only when that is all that is due (buildNow and the core's builds build).
    this.refilling = this.refills.has(probe) && !this.scheduler.probeInfo(probe)?.needsBuild;
    this.refills.delete(probe);
    if (this.refilling) {
      // A refill: no images, the probe's own map as the previous map, the others' newer data.
      if (!this.probes.get(probe)?.radiance) return false;
      this.buildImages = 0;
      this.strategy.beginBuild(probe, []);
      return true;
    }
    // Solved again only if images came or went since the last solve (often the same frame's).
    if (this.radiometry?.stale) this.solveRadiometry();
    const plan = this.scheduler.buildPlan(probe);
    const images = this.keptImages(probe);
    // Recorded before a refusal too: the decision was made on these images (finishPendingWork would otherwise ask again).
    this.builtImageIds.set(probe, images.map((img) => img.imageId));
    if (this.drift?.stale.has(probe)) this.staleBuiltAt.set(probe, this.sessionSeconds);
    this.drift?.built(probe);
    if (!this.strategy.mayRebuildFrom(images.length, plan.length) && this.probes.get(probe)?.radiance) {
      // Rebuilding from what is left would throw away data the built map holds: keep it.
      this.scheduler.markBuilt(probe);
      return false;
    }
    // The filter's latest estimate for the images it corrects; what each is accumulated with.
    this.drift?.refresh(images);
    for (const img of images) img.builtOrientation = [...img.worldFromCamera.orientation];
    this.buildImages = images.length;
    this.buildImageList = images;
    this.strategy.beginBuild(probe, images);
    return true;
  }

  /**
   * Whether the build of `probe` waits for the worker's radiometry solve: one is on its
   * way, or the store changed since the last and this probe has not waited yet (then one
   * is asked for). A probe waits for one solve only: images kept meanwhile keep their
   * frame's estimate, so a steady stream of kept images cannot hold the build back.
   */
  private radiometryWait(probe: number): boolean {
    const r = this.radiometry;
    if (!r?.solvesInWorker) return false;
    const waited = this.solveWaitedFor;
    if (waited?.probe === probe) return !r.isAnswered(waited.request);
    if (!r.solving && r.stale) this.solveRadiometry();
    if (!r.solving) return false;
    this.solveWaitedFor = { probe, request: r.latestRequest };
    return true;
  }

  private extractBuild(): void {
    const probe = this.queue.inProgress!;
    const started = performance.now();
    const previous = this.probes.get(probe)?.radiance ?? null;
    const radiance = this.probes.radianceTarget(probe, this.clock);
    this.strategy.extract(probe, radiance, { previous, neighbours: this.neighbours(probe), platform: this.platformPrior });
    this.extracted = { probe, radiance };
    this.extractedMs = performance.now() - this.buildStarted;
    // A new map version from here on (the map holds the new extraction; registrations
    // against it while its read-back is on its way count for it): its bias (the remaining
    // mean error of the images it was built from) is the filter's to estimate.
    if (this.drift && !this.refilling) {
      const version = this.drift.newMapVersion(probe, this.sessionSeconds, this.buildImageList);
      this.mapVersions.set(probe, version);
      // Its images without a registration of their own are registered to it (the rest of their view: the other images).
      this.drift.retry(this.buildImageList, radiance, version, this.inverseResponse);
    }
    this.noteExtractionStep('extract', performance.now() - started);
  }

  /** Whether the extracted build's read-back may be collected, `frames` frames after its extraction (extractionReadback.ts). */
  private extractionReady(frames: number): boolean {
    if (this.options.extractionReadback === 'sync') return true;
    const fixed = this.options.extractionReadFrames;
    if (fixed !== null) return frames >= fixed;
    return frames >= MAX_EXTRACTION_WAIT_FRAMES || (frames >= 1 && this.strategy.extractionFencePassed);
  }

  private finishBuild(): { probe: number; radiance: LayeredTarget } {
    const { probe, radiance } = this.extracted!;
    this.extracted = null;
    const started = performance.now();
    this.strategy.completeExtraction();
    this.keepClippedSources(probe, radiance);
    this.placeMainLight(probe, radiance);
    this.noteExtractionStep('finish', performance.now() - started);
    if (this.refilling) {
      this.refillCount++;
      return { probe, radiance };
    }
    this.probes.get(probe)!.builds++;
    this.scheduler.markBuilt(probe);
    this.buildImageList = [];
    this.completedBuilds.push({ probe, images: this.buildImages, milliseconds: this.extractedMs });
    // The probes that share this one's map fill their holes from it again (not from a refill: no ping-pong).
    if (this.options.fill === 'shared') for (const n of this.sharingProbes(probe)) this.refills.add(n.probe);
    return { probe, radiance };
  }

  /** The probe's clipped sources after an extraction (carryClippedSources says which estimate stands where). */
  private keepClippedSources(probe: number, radiance: LayeredTarget): void {
    const maps = this.probes.get(probe)!;
    const now = this.strategy.lastClipped;
    if (!now) return;
    const { record, reapply } = carryClippedSources(maps.clipped, now);
    maps.clipped = record;
    if (reapply) applyClippedPatch(this.gpu.gl, radiance, reapply);
  }

  /**
   * The platform's main light into the extracted map where the camera has not looked
   * (platformMainLight.ts decides: the capture's own source estimate and its data stand
   * where they exist). Needs the map's read-back and the prior's scale (hdrCapture.ts
   * reads both when the platform's estimate is the prior).
   */
  private placeMainLight(probe: number, radiance: LayeredTarget): void {
    const light = this.platform.mainLight(this.options.platformEstimate);
    const read = this.strategy.lastExtractedMap;
    if (!light) {
      this.mainLights.delete(probe);
      this.lastMainLight = null; // the overlay does not name an outcome of a light no longer given
      return;
    }
    const modelled = (this.probes.get(probe)!.clipped?.sources ?? []).filter((s) => s.modelled).map((s) => s.direction);
    const outcome = placePlatformMainLight(read?.faces ?? [], radiance.size, light, read?.platformScale ?? null, modelled);
    this.mainLights.set(probe, outcome);
    this.lastMainLight = outcome;
    if (outcome.kind === 'added') applyClippedPatch(this.gpu.gl, radiance, { texels: outcome.texels, rgb: outcome.rgb });
  }

  /** What the last build of `probe` did with the platform's main light, or null (none given, or not used). */
  mainLightOutcome(probe: number): MainLightOutcome | null {
    return this.mainLights.get(probe) ?? null;
  }

  /**
   * The built maps of the nearest other probes (at most MAX_SHARED_NEIGHBOURS, within
   * MAX_SHARE_DISTANCE_METRES), weighted 1 / d^2 between probe centres: the directions a
   * probe lacks, under the distant-light assumption the projection already makes.
   */
  neighbours(probe: number): OtherData['neighbours'] {
    return this.sharingProbes(probe)
      .slice(0, MAX_SHARED_NEIGHBOURS)
      .map((n) => ({ map: n.map, weight: neighbourWeight(n.distanceMetres) }));
  }

  /**
   * The platform's light estimate (WebXR SH9 radiance, 27 floats, in the capture's
   * space) or null: per options.platformEstimate the next builds take it, at the
   * capture's scale, where no data is near (holeFill.ts).
   */
  setPlatformEstimate(sh: ArrayLike<number> | null): void {
    this.platform.setSh(sh);
  }

  /**
   * The platform's reflection cube map (WebXR getReflectionCubeMap: a cube texture of this
   * context) and the rotation from the capture's space into its probe's (3 x 3,
   * column-major), copied now; null forgets it. With platformEstimate 'reflection' it is
   * the holes' prior from the next build.
   */
  setPlatformReflection(source: WebGLTexture | null, probeFromCapture: Float32Array): void {
    this.platform.setReflection(source, probeFromCapture);
  }

  /** The platform's main light in the capture's space (platformMainLight.ts), or null. */
  setPlatformMainLight(light: PlatformMainLight | null): void {
    this.platform.setMainLight(light);
  }

  /** The platform's estimate as the prior the next build takes (null: the up/down fit). */
  private get platformPrior(): PlatformEstimate | null {
    return this.platform.prior(this.options.platformEstimate);
  }

  /** What fills the directions the probe's images did not see, for the overlay. */
  get fillDescription(): string {
    if (this.options.fill === 'ambient') return 'holes: flat ambient colour (thesis)';
    const p = this.platformPrior;
    const prior = p === null ? 'up/down fit to the data' : p.kind === 'cube' ? "the platform's reflection cube map at the capture's scale" : "the platform's SH light estimate at the capture's scale";
    const holes = `holes: ${this.options.fill === 'shared' ? "previous map, other probes' maps, then " : 'previous map, then '}pull-push over ${prior}`;
    return this.lastMainLight ? `${holes}; ${describeMainLight(this.lastMainLight)}` : holes;
  }

  /** The drift correction for the overlay: off, or its yaw estimate and registrations (and a worker failure, named). */
  get driftDescription(): string {
    const d = this.driftState;
    if (!d) return this.options.mode === 'hdr' ? "drift: tracker's poses (correction off)" : "drift: tracker's poses";
    const state = `yaw ${d.offsetDegrees[0] >= 0 ? '+' : ''}${d.offsetDegrees[0].toFixed(2)} deg, ${d.registered} images registered, ${d.refused} refused`;
    return d.workerFailure ? `drift: held at ${state}; ${d.workerFailure}` : `drift: ${state}`;
  }

  /** Built probes within sharing distance of `probe`, nearest first, itself excluded. */
  private sharingProbes(probe: number): Array<{ probe: number; map: LayeredTarget; distanceMetres: number }> {
    const site = this.scheduler.probeInfo(probe);
    if (!site) return [];
    const out: Array<{ probe: number; map: LayeredTarget; distanceMetres: number }> = [];
    for (const n of this.scheduler.nearestProbes(site.centre[0], site.centre[2], 64)) {
      const map = this.probes.get(n.probe)?.radiance;
      if (n.probe !== probe && map && n.horizontalDistance <= MAX_SHARE_DISTANCE_METRES) out.push({ probe: n.probe, map, distanceMetres: n.horizontalDistance });
    }
    return out;
  }

  /** Refills finished: a probe's extraction again with newer maps of other probes (no images accumulated). */
  get refillsDone(): number {
    return this.refillCount;
  }

  /** Where the lit object stands (world metres): the memory budget evicts the images and maps of the two probes nearest it last. */
  setFocusPoint(position: readonly number[] | null): void {
    this.focus = position ? [position[0]!, position[2]!] : null;
  }

  /** The ambient colour of the last finished build ([0, 0, 0] before one; no read-back). */
  lastAmbient(): [number, number, number] {
    return this.strategy.lastAmbient();
  }

  memoryBytes(): { images: number; maps: number } {
    let maps = this.probes.mapBytes();
    for (const m of this.probes.all()) maps += this.strategy.probeBytes(m.probe) + (this.dependents?.bytes(m.probe) ?? 0);
    return { images: this.images.bytes, maps };
  }

  private enforceBudget(): void {
    const busy = new Set([this.queue.inProgress, this.queue.postInFlight].filter((p): p is number => p !== null));
    this.probes.enforceBudget({
      budgetBytes: this.options.memoryBudgetBytes,
      totalBytes: () => {
        const m = this.memoryBytes();
        return m.images + m.maps;
      },
      releaseImages: (probe) => {
        this.evictionCounts.images++;
        // With a hole fill the core forgets them too, so the probe's cones refill and it
        // keeps growing (a rebuild blends its previous map in); with the thesis's flat
        // fill the core keeps them and the built map is never rebuilt from fewer.
        if (this.options.fill !== 'ambient') for (const id of this.scheduler.forgetImages(probe)) this.radiometry?.remove(id);
        for (const id of this.images.releaseProbe(probe)) this.radiometry?.remove(id);
      },
      dropMap: (probe) => {
        this.evictionCounts.maps++;
        this.strategy.dropProbe(probe);
        this.probes.dropMap(probe);
        this.builtImageIds.delete(probe);
        this.dependents?.dropped(probe);
      },
      keepImages: new Set([this.queue.inProgress].filter((p): p is number => p !== null)),
      keepMap: busy,
      favour: new Set(this.focus ? this.scheduler.nearestProbes(this.focus[0], this.focus[1], 2).map((p) => p.probe) : []),
    });
  }

  /** How often the memory budget took a probe's images, and its map (the soak checks both happen). */
  readonly evictionCounts = { images: 0, maps: 0 };

  /** Kept images on the GPU: the UI and tests. */
  get imageCount(): number {
    return this.images.count;
  }

  /** GPU bytes of the kept images of one probe, or of all. */
  imageBytes(probe?: number): number {
    return probe === undefined ? this.images.bytes : this.images.probeBytes(probe);
  }

  dispose(): void {
    this.drift?.dispose();
    this.worker?.dispose();
    this.scheduler.dispose();
    this.images.dispose();
    this.probes.dispose();
    this.strategy.dispose();
    this.radiometry?.dispose();
    this.platform.dispose();
    this.gpu.gl.deleteTexture(this.inverseResponse);
  }
}
