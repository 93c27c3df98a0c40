// The app's data flow, one path for every source:
//   source (a SessionPlayer over a replay or synthetic session, or live AR's XR frames)
//     -> ProbePipeline (the core's decision, GPU capture, then IBL after each build)
//     -> SceneRenderer (the frame drawn from the scene's state).
// The controller holds that state (the current source and its capture, the object and
// where it stands, the user's settings), switches sources, and restores everything
// after a lost WebGL context.
import { clipText } from '../common/untrustedText';
import type { Vec3 } from '../common/vec';
import { type CaptureOptions, DEFAULT_CAPTURE } from '../capture/captureOptions';
import type { CaptureSession } from '../capture/captureSession';
import type { FrameDecision } from '../core/captureScheduler';
import type { GltfSceneData, LumicapCoreModule } from '../core/lumicap_core';
import { type ExportFormat, encodeProbe, sessionZip } from '../export/probeExport';
import { captureKey, loadCapture, saveCapture } from './captureStore';
import { type ProbeSnapshot, exportableProbes, exposureScaleOf, snapshotProbe } from '../export/probeSnapshot';
import { probeGpu } from '../gpu/capabilities';
import { GpuContext } from '../gpu/gpuContext';
import { IblProcessor } from '../ibl/iblProcessor';
import { ProbePipeline } from '../ibl/probePipeline';
import { type Fetcher, loadGltfAsset, parseGltfInWorker } from '../render/gltfAsset';
import type { DiffuseSource } from '../render/objectRenderer';
import { cameraFromWorld, clipFromCamera, multiply } from '../render/cameraMatrices';
import { type FloorPlacement, floorAhead } from '../render/placement';
import type { LightingMode } from '../render/sceneLighting';
import { objectProbeHint } from './guidance';
import { type CameraView, type GroundTruthLighting, type SceneState, SceneRenderer } from '../render/sceneRenderer';
import type { CalibrationBracket, Frame } from '../sources/frame';
import type { FrameSource, SourceInfo } from '../sources/frameSource';
import type { LiveLightEstimate } from '../sources/live/xrLightEstimation';
import { SessionError } from '../sources/sessionErrors';
import { type PlaybackSpeed, SessionPlayer } from '../sources/sessionPlayer';
import { type CalibrationOrigin, type CalibrationState, NO_CALIBRATION, calibrateBracketInWorker } from './calibration';
import { AnimationPlayer } from './animationPlayer';
import { FrameClock } from './frameClock';
import { watchContextLoss } from './gpuLifecycle';
import { loadGroundTruth } from './groundTruth';

export interface AppView {
  frame(frame: Frame, count: number): void;
  /** hint: where the object's probe lacks data (guidance.ts). */
  capture(session: CaptureSession, decision: FrameDecision, hint: string): void;
  source(source: FrameSource, player: SessionPlayer): void;
  playing(isPlaying: boolean, ended: boolean): void;
  /** Playback wrapped around to the first frame (loop on); `loops` counts the wraps. */
  looped?(loops: number): void;
  error(message: string): void;
  lighting?(description: string): void;
  /** Where the response prior of the capture came from (a bracket calibration, or sRGB). */
  calibration?(state: CalibrationState): void;
  /** What is kept on the device for the next visit (probes restored, kept, or why not). */
  storage?(message: string): void;
}

/** What the user chose; changed through the controller's setters. */
export interface AppSettings {
  capture: Partial<CaptureOptions>;
  /** false: frames are shown and the object lit, but nothing is captured (?capture=off). */
  captureEnabled: boolean;
  /** A second copy of the object, beside the first, lit by the ground-truth panorama (synthetic sessions). */
  splitView: boolean;
  showPreview: boolean;
  /** Diffuse from the irradiance cube (default) or SH9 (?diffuse=sh9). */
  diffuse: DiffuseSource;
  lightingMode: LightingMode;
  /** The object's shadow on the floor, from the light it is lit by (?shadow=off: none). */
  groundShadow: boolean;
  /** Keep a replayed session's probes on the device for the next visit (captureStore.ts; ?keep=0: not). */
  keepCaptures: boolean;
}

export const DEFAULT_SETTINGS: AppSettings = { capture: {}, captureEnabled: true, splitView: false, showPreview: true, diffuse: 'irradiance-cube', lightingMode: 'captured', groundShadow: true, keepCaptures: true };

export type AppEvent = 'frame' | 'build' | 'gpu-lost' | 'gpu-restored';

/** Debug (tests): the share of a shown frame's view that the placed object covers. */
export interface ObjectCoverageSample {
  index: number;
  timestampSeconds: number;
  /** 0..1 of the camera image's pixels, from the object's own mask (ObjectRenderer.coverage). */
  fraction: number;
}

export class AppController {
  readonly settings: AppSettings;
  // GPU objects: made again after a lost WebGL context.
  private gpu!: GpuContext;
  private ibl!: IblProcessor;
  private scene!: SceneRenderer;
  private source: SourceInfo | null = null;
  private player: SessionPlayer | null = null;
  private pipeline: ProbePipeline | null = null;
  /** The loaded object's data, kept to upload it again after a lost context. */
  private model: GltfSceneData | null = null;
  private animation: AnimationPlayer | null = null;
  private modelName = '';
  private placement: FloorPlacement | null = null;
  private placementGiven = false;
  private groundTruth: GroundTruthLighting | null = null;
  private readonly clock = new FrameClock();
  /** Per probe, the exposure its debug cross is shown at (18% grey at the ambient level). */
  private readonly previewExposure = new Map<number, number>();
  /** Frames at or before this time were captured already (a seek back shows them only). */
  private lastCapturedSeconds = -Infinity;
  /** The kept-capture key of the current source (null: not kept), and the CPU copies count of the last write. */
  private keep: { key: string; label: string; copies: number; timer: ReturnType<typeof setTimeout> | null } | null = null;
  /** Whether this capture's frames carried exposure times (the exports state their units from it). */
  private measuredExposure = false;
  /** The index of that frame: delivered again (a loop's last frame, a seek to it), it is not captured twice. */
  private lastCapturedIndex = -1;
  private shown = 0;
  private lastLighting = '';
  private gpuLost = false;
  private gpuRestores = 0;
  /** The response prior of the current capture (for sources without a response). */
  private calibrationState: CalibrationState = NO_CALIBRATION;
  /** Counts opens, so a slow calibration of a source the user already left is dropped. */
  private opening = 0;
  private resumeAfterRestore = false;
  private readonly listeners = new Map<AppEvent, Set<() => void>>();
  /** Debug: per shown frame, the object's share of the view (null: not recording). */
  private coverageLog: ObjectCoverageSample[] | null = null;

  constructor(
    readonly gl: WebGL2RenderingContext,
    private readonly core: LumicapCoreModule,
    private readonly view: AppView,
    settings: Partial<AppSettings> = {},
  ) {
    this.settings = { ...DEFAULT_SETTINGS, ...settings };
    this.createGpu();
    watchContextLoss(gl.canvas as HTMLCanvasElement, {
      lost: () => {
        this.gpuLost = true;
        this.resumeAfterRestore = this.player?.isPlaying ?? false;
        this.player?.pause();
        this.view.error('The GPU context was lost; restoring it (captured probes are kept)…');
        this.emit('gpu-lost');
      },
      restored: () => this.restoreGpu(),
      failed: (message) => this.view.error(message),
    });
  }

  private createGpu(): void {
    this.gpu = new GpuContext(this.gl);
    this.ibl = new IblProcessor(this.gpu);
    this.scene = new SceneRenderer(this.gpu, this.ibl);
    this.scene.lighting.mode = this.settings.lightingMode;
    this.scene.setCameraResponse(this.source?.cameraResponse ?? null);
  }

  /** Everything on the GPU made again; built probe maps come back from their CPU copies. */
  private async restoreGpu(): Promise<void> {
    // Extensions belong to the context: the float render targets need them enabled again.
    const gpu = probeGpu(this.gl);
    if (gpu.missing.length > 0) throw new Error(`the restored context lacks ${gpu.missing.join(', ')}`);
    this.createGpu();
    if (this.model) await this.scene.objects.setModel(this.model);
    this.pipeline?.restoreGpu(this.gpu, this.ibl);
    const source = this.player?.source ?? null;
    source?.restoreGpu?.(this.gpu);
    this.groundTruth = null;
    if (source) void this.loadGroundTruthOf(source);
    this.gpuLost = false;
    this.gpuRestores++;
    this.view.error('');
    this.emit('gpu-restored');
    if (this.resumeAfterRestore) this.player?.play();
  }

  // ---- events ----

  on(event: AppEvent, listener: () => void): () => void {
    let set = this.listeners.get(event);
    if (!set) this.listeners.set(event, (set = new Set()));
    set.add(listener);
    return () => set.delete(listener);
  }

  private emit(event: AppEvent): void {
    for (const l of this.listeners.get(event) ?? []) l();
  }

  // ---- state, read-only ----

  get currentPlayer(): SessionPlayer | null {
    return this.player;
  }
  /** The capture of the current source (replay, synthetic or live). */
  get capture(): ProbePipeline | null {
    return this.pipeline;
  }
  get anchor(): Vec3 | null {
    return this.placement?.anchor ?? null;
  }
  get framesShown(): number {
    return this.shown;
  }
  get lighting(): string {
    return this.lastLighting;
  }
  get gpuState(): { lost: boolean; restores: number } {
    return { lost: this.gpuLost, restores: this.gpuRestores };
  }
  /** Where the current capture's response prior came from, and what happened. */
  get calibration(): CalibrationState {
    return this.calibrationState;
  }
  get hasGroundTruth(): boolean {
    return this.groundTruth !== null;
  }
  get modelLoaded(): boolean {
    return this.scene.objects.loaded;
  }
  /** Debug: the object's share of each frame shown since recordObjectCoverage(true), or null. */
  get objectCoverage(): readonly ObjectCoverageSample[] | null {
    return this.coverageLog;
  }
  /** The app's frame clock (session seconds shown), which times the cross-fade. */
  get clockSeconds(): number {
    return this.clock.seconds;
  }

  // ---- settings ----

  setCaptureEnabled(on: boolean): void {
    this.settings.captureEnabled = on;
  }
  setSplitView(on: boolean): void {
    this.settings.splitView = on;
  }
  setDiffuse(d: DiffuseSource): void {
    this.settings.diffuse = d;
  }
  setLightingMode(mode: LightingMode): void {
    this.settings.lightingMode = mode;
    this.scene.lighting.mode = mode;
  }
  /** A new capture method (HDR or SDR) re-opens the current session from the start. */
  setCaptureMode(mode: 'hdr' | 'sdr', speed: PlaybackSpeed): void {
    if ((this.settings.capture.mode ?? 'hdr') === mode) return;
    this.settings.capture = { ...this.settings.capture, mode };
    if (this.player?.source) this.reopen(speed);
  }
  /** Where the object stands (world, metres), instead of 1 m ahead of the first frame. */
  setAnchor(anchor: Vec3): void {
    this.placement = { anchor, right: this.placement?.right ?? [1, 0, 0] };
    this.placementGiven = true;
  }
  /**
   * Debug, for tests (automation's debug.recordObjectCoverage): from now on, count the
   * pixels the placed object covers in each shown frame (a mask draw and a readback per
   * frame; off by default). Starting again clears the log.
   */
  recordObjectCoverage(on: boolean): void {
    this.coverageLog = on ? [] : null;
  }
  /** The platform's light estimate (live AR: WebXR light estimation's SH9). */
  setPlatformSh(coefficients: ArrayLike<number>): void {
    this.scene.lighting.setPlatformSh(coefficients);
    this.pipeline?.capture.setPlatformEstimate(coefficients);
  }

  /**
   * The platform's whole estimate in the capture's space (live AR): its SH9 for the
   * lighting before a probe and the capture's prior, its main light, and its reflection
   * cube map when it changed (a texture of this context; copied now), else null.
   */
  setPlatformLight(estimate: LiveLightEstimate, reflection: WebGLTexture | null): void {
    // The cube lights the object before the first probe too, unless ?platform= says SH only;
    // taken before the SH so a first cube is prefiltered once (the SH then waits behind it).
    if (reflection && (this.settings.capture.platformEstimate ?? DEFAULT_CAPTURE.platformEstimate) === 'reflection') this.scene.lighting.setPlatformReflection(reflection, estimate.probeFromCapture);
    this.setPlatformSh(estimate.sh);
    const capture = this.pipeline?.capture;
    if (!capture) return;
    capture.setPlatformMainLight(estimate.mainLight);
    if (reflection) capture.setPlatformReflection(reflection, estimate.probeFromCapture);
  }

  /**
   * Loads the glTF object to place, from a URL or (with `fetcher`) from the user's files;
   * returns it, with the loader's warnings. On failure the object shown stays (errors
   * are the caller's to show).
   */
  async loadModel(url: string, fetcher?: Fetcher, pageUrl?: string): Promise<GltfSceneData> {
    const model = await loadGltfAsset(parseGltfInWorker, url, fetcher, pageUrl); // parsed off the main thread
    await this.scene.objects.setModel(model);
    this.model = model;
    this.animation = AnimationPlayer.forModel(model);
    const file = url.split('/').pop() ?? url;
    let name = file;
    try {
      name = decodeURIComponent(file);
    } catch {
      /* shown as written */
    }
    this.modelName = clipText(name, 80);
    return model;
  }

  /** The placed object's file name, the loader's warnings and its animation, null when none is loaded. */
  get modelInfo(): { name: string; warnings: readonly string[]; animation: { clip: string; playing: boolean } | null } | null {
    if (!this.model) return null;
    return { name: this.modelName, warnings: this.model.warnings, animation: this.animation ? { clip: this.animation.clipName, playing: this.animation.playing } : null };
  }

  /** The clip time and the renderer's geometry version of the last pose set (poseObject). */
  private posedAtSeconds = Number.NaN;
  private posedModel = -1;

  /** Plays or pauses the object's animation (it loops; nothing happens without one). */
  setAnimationPlaying(on: boolean): void {
    this.animation?.setPlaying(on, performance.now());
  }

  // The object's pose for the frame about to be drawn (its animation, if it has one).
  private poseObject(): void {
    if (!this.animation) return;
    const now = performance.now();
    const seconds = this.animation.seconds(now);
    // A paused clip keeps its pose: setting it again would make the ground shadow again every frame.
    if (seconds === this.posedAtSeconds && this.posedModel === this.scene.objects.geometryVersion) return;
    this.scene.objects.setPose(this.animation.poseAt(now));
    this.posedAtSeconds = seconds;
    this.posedModel = this.scene.objects.geometryVersion;
  }

  // ---- sources ----

  /** Restarts the current source from its first frame with the current capture options. */
  reopen(speed: PlaybackSpeed): void {
    const source = this.player?.source;
    if (!source) return;
    void this.open(source, { speed, loop: this.player!.loop });
  }

  /**
   * Switches to a new recorded or rendered source; the previous one is stopped and
   * released. A source without the camera's response but with a calibration bracket is
   * calibrated first (its response becomes the self-calibration's prior). loop: start
   * again at the first frame after the last (the bundled demo): frames come round again
   * with their own timestamps, shown and lit but not captured twice (onPlayedFrame).
   */
  async open(source: FrameSource, { autoplay = true, speed = 1 as PlaybackSpeed, loop = false, restoreKept = false } = {}): Promise<void> {
    // Refused before anything is stopped: the current source keeps playing.
    const maxSide = Number(this.gl.getParameter(this.gl.MAX_TEXTURE_SIZE));
    if (source.largestImageSide > maxSide) {
      source.dispose();
      throw new SessionError('image-too-large', `the session's images are up to ${source.largestImageSide} pixels wide or high; this GPU's textures hold at most ${maxSide}`);
    }
    const token = ++this.opening;
    this.player?.pause();
    if (this.player && this.player.source !== source) this.player.source.dispose();
    this.player = null;
    const calibration = await this.calibrationOf(source);
    if (token !== this.opening) return; // another source was opened meanwhile
    this.begin(source, calibration);
    await this.keepCapturesOf(source, restoreKept);
    if (token !== this.opening) return;
    void this.loadGroundTruthOf(source);
    const player = new SessionPlayer(source, {
      frame: (f) => this.onPlayedFrame(f, source),
      ended: () => {
        this.view.playing(false, true);
        // No frame comes after the last to collect a build's read-back or run its IBL.
        if (!this.gpuLost) this.pipeline?.capture.finishInFlightWork();
        void this.keepNow(); // the last builds, before the user leaves
      },
      looped: (loops) => this.view.looped?.(loops),
      error: (e) => {
        this.view.error(e.message);
        this.view.playing(false, false);
      },
    });
    player.speed = speed;
    player.loop = loop;
    this.player = player;
    this.view.source(source, player);
    if (autoplay) {
      player.play();
      this.view.playing(true, false);
    } else {
      void player.seek(0);
    }
  }

  /**
   * Live AR: the same capture for the XR camera's frames (WebXR gives no exposure or
   * response: both come from the pixels, the phone's stored calibration as the prior),
   * replacing any replay. Frames come in through processLiveFrame.
   */
  beginLive(source: SourceInfo, calibration: CalibrationState = NO_CALIBRATION): ProbePipeline {
    this.opening++;
    this.player?.pause();
    this.player?.source.dispose();
    this.player = null;
    return this.begin(source, calibration);
  }

  /** A bracket through the core's calibration (AlignMTB, CalibrateDebevec), in a core worker. */
  calibrateBracket(bracket: CalibrationBracket, origin: CalibrationOrigin): ReturnType<typeof calibrateBracketInWorker> {
    return calibrateBracketInWorker(this.core, bracket, origin);
  }

  /** The response prior for a source: its own bracket calibrated, when it has no response. */
  private async calibrationOf(source: FrameSource): Promise<CalibrationState> {
    if (source.cameraResponse !== null || !source.calibrationBracket) return NO_CALIBRATION;
    try {
      const bracket = await source.calibrationBracket();
      return bracket ? (await calibrateBracketInWorker(this.core, bracket, 'session bracket')).state : NO_CALIBRATION;
    } catch (e) {
      return { ...NO_CALIBRATION, message: `the session's calibration bracket could not be read: ${(e as Error).message}; the response prior stays sRGB` };
    }
  }

  /**
   * A replayed session's probes across page reloads (captureStore.ts): with `restore`,
   * probes kept from an earlier visit come back now (the object is lit at once; frames up
   * to the last one captured are shown, not captured again); from now on each new build
   * is kept. A failure to read or keep says why and changes nothing else.
   */
  private async keepCapturesOf(source: FrameSource, restore: boolean): Promise<void> {
    const pipeline = this.pipeline!;
    const key = this.settings.keepCaptures && this.settings.captureEnabled ? await captureKey(source, pipeline.capture.options).catch(() => null) : null;
    if (!key || this.pipeline !== pipeline) return;
    this.keep = { key, label: source.label, copies: 0, timer: null };
    pipeline.onLightingPublished = () => this.scheduleKeep();
    if (!restore) return;
    try {
      const kept = await loadCapture(key);
      if (!kept || this.pipeline !== pipeline) return;
      const probes = pipeline.capture.restorePersisted(kept.capture);
      this.lastCapturedSeconds = kept.lastCapturedSeconds;
      this.lastCapturedIndex = kept.lastCapturedIndex;
      this.keep.copies = pipeline.capture.cpuCopiesMade; // the restored maps are what is kept
      this.view.storage?.(`${probes.length} probes kept from the visit of ${kept.savedAt.slice(0, 16).replace('T', ' ')} UTC: lit at once; frames up to ${kept.lastCapturedSeconds.toFixed(1)} s are not captured again`);
      this.emit('build');
    } catch (e) {
      this.view.storage?.(`kept probes not used: ${(e as Error).message}`);
    }
  }

  /** Debug: the CPU copies count the last kept write had (null: nothing kept in this capture). */
  get keptCopies(): number | null {
    return this.keep && this.keep.copies > 0 ? this.keep.copies : null;
  }

  /** Keeps what is new now (the page is being hidden or left: a debounced write may not come). */
  flushKeep(): void {
    if (this.keep?.timer != null) void this.keepNow();
  }

  /** Keeps the capture a moment after new lighting (builds come in bursts). */
  private scheduleKeep(): void {
    const keep = this.keep;
    if (!keep || keep.timer !== null) return;
    keep.timer = setTimeout(() => void this.keepNow(), 1500);
  }

  private async keepNow(): Promise<void> {
    const keep = this.keep;
    const pipeline = this.pipeline;
    if (!keep || !pipeline) return;
    if (keep.timer !== null) clearTimeout(keep.timer);
    keep.timer = null;
    // Each build and refill ends with a CPU copy of its map: no new copy, nothing to write
    // (a restore publishes lighting too).
    if (pipeline.capture.cpuCopiesMade === keep.copies) return;
    const state = pipeline.capture.persistentState();
    if (state.maps.length === 0) return;
    try {
      await saveCapture(keep.key, keep.label, state, this.lastCapturedSeconds, this.lastCapturedIndex);
      keep.copies = state.copies;
      this.view.storage?.(`${state.maps.length} probes kept on this device for the next visit`);
    } catch (e) {
      this.view.storage?.(`the probes could not be kept for the next visit: ${(e as Error).message} (what was kept before is unchanged)`);
    }
  }

  /** A fresh capture and scene state for a source. */
  private begin(source: SourceInfo, calibration: CalibrationState): ProbePipeline {
    if (this.keep?.timer) clearTimeout(this.keep.timer);
    this.keep = null;
    this.pipeline?.dispose();
    this.source = source;
    this.calibrationState = calibration;
    this.view.calibration?.(calibration);
    this.pipeline = new ProbePipeline(this.gpu, this.core, this.ibl, source.cameraResponse, { ...this.settings.capture, responsePrior: calibration.model });
    this.scene.setCameraResponse(source.cameraResponse);
    this.scene.lighting.reset();
    if (this.groundTruth) this.groundTruth.release(), (this.groundTruth = null);
    if (!this.placementGiven) this.placement = null;
    this.previewExposure.clear();
    this.lastCapturedSeconds = -Infinity;
    this.lastCapturedIndex = -1;
    this.measuredExposure = false;
    this.shown = 0;
    this.clock.reset();
    return this.pipeline;
  }

  private async loadGroundTruthOf(source: SourceInfo): Promise<void> {
    let gt: GroundTruthLighting | null;
    try {
      gt = await loadGroundTruth(this.gpu, this.ibl, source);
    } catch (e) {
      if (this.source === source) this.view.error(`No split view: ${(e as Error).message}`);
      return;
    }
    if (this.source === source) this.groundTruth = gt;
    else gt?.release();
  }

  // ---- per frame ----

  /** One frame through the capture (core decision, GPU capture, a share of the build work). */
  private captureFrame(frame: Frame, source: SourceInfo): FrameDecision {
    const pipeline = this.pipeline!;
    if (frame.exposure.source !== 'unknown' && frame.exposure.seconds > 0) this.measuredExposure = true;
    const buildsBefore = pipeline.capture.completedBuilds.length;
    pipeline.capture.setFocusPoint(this.placement?.anchor ?? null); // the budget keeps the object's probes longest
    const decision = pipeline.onFrame(frame, source.capabilities);
    const builds = pipeline.capture.completedBuilds;
    if (builds.length > buildsBefore) {
      // Tone-map the debug view around the new map's ambient level (18% grey).
      const a = pipeline.capture.lastAmbient();
      const lum = 0.2126 * a[0] + 0.7152 * a[1] + 0.0722 * a[2];
      this.previewExposure.set(builds[builds.length - 1]!.probe, lum > 0 ? 0.18 / lum : 1);
      // The self-calibrated response (a phone) renders the object as the camera would.
      this.scene.setCameraResponse(pipeline.capture.cameraResponse);
      this.emit('build');
    }
    return decision;
  }

  /** A frame delivered by the player: captured (unless off or already seen), then drawn. */
  private onPlayedFrame(frame: Frame, source: FrameSource): void {
    if (this.gpuLost) return; // playback is paused; a frame decoded just before the loss is dropped
    // The default placement: on the floor, 1 m ahead of the first frame.
    if (!this.placement) this.placement = floorAhead(frame.worldFromCamera);
    // After a seek back or a loop (timestamps start again from the first frame's), frames
    // already captured are shown but not fed to the core again (it requires time order);
    // capture resumes past the latest one. The latest one itself, delivered again (a
    // loop's last frame, or the first after a paused open's seek), is not captured twice.
    let decision: FrameDecision | null = null;
    const seen = frame.timestampSeconds < this.lastCapturedSeconds || (frame.timestampSeconds === this.lastCapturedSeconds && frame.index === this.lastCapturedIndex);
    if (this.settings.captureEnabled && !seen) {
      this.lastCapturedSeconds = frame.timestampSeconds;
      this.lastCapturedIndex = frame.index;
      decision = this.captureFrame(frame, source);
    }
    const now = this.clock.advance(frame.timestampSeconds);
    const measured = frame.exposure.source !== 'unknown' && frame.exposure.seconds > 0;
    // Without an exposure time, the capture's estimate for this frame (when it captured it).
    const exposure = measured ? frame.exposure.seconds : decision ? this.pipeline!.capture.frameExposureSeconds : 1;
    this.poseObject();
    const lighting = this.scene.drawFrame(frame, this.sceneState(decision), now, exposure);
    if (this.coverageLog && this.placement) {
      const clipFromWorld = multiply(clipFromCamera(frame.intrinsics), cameraFromWorld(frame.worldFromCamera));
      const fraction = this.scene.objects.coverage(clipFromWorld, this.placement.anchor, frame.intrinsics.width, frame.intrinsics.height);
      this.coverageLog.push({ index: frame.index, timestampSeconds: frame.timestampSeconds, fraction });
    }
    if (lighting !== null) {
      this.lastLighting = lighting;
      this.view.lighting?.(lighting);
    }
    this.shown++;
    this.view.frame(frame, source.frameCount);
    if (decision) this.view.capture(this.pipeline!.capture, decision, objectProbeHint(this.pipeline!, this.placement?.anchor ?? null, frame.worldFromCamera.orientation));
    this.emit('frame');
  }

  /** Live AR: a camera frame from the XR session through the same capture. */
  processLiveFrame(frame: Frame): FrameDecision {
    return this.captureFrame(frame, this.source!);
  }

  /** Live AR: advances the frame clock to the XR frame's time (seconds). */
  tick(timeSeconds: number): void {
    this.clock.advance(timeSeconds);
  }

  /** Live AR: places the object (a hit-test result or 1 m ahead on the floor). */
  place(anchor: Vec3, right: Vec3 = this.placement?.right ?? [1, 0, 0]): void {
    this.placement = { anchor, right };
  }

  /**
   * Live AR: the object with one XR view's matrices, into the framebuffer and viewport the
   * caller bound (the XR layer's); returns which light it got (null: nothing placed).
   */
  drawObjectForView(view: CameraView, exposureSeconds: number): string | null {
    this.poseObject();
    const lighting = this.scene.drawObject(view, this.sceneState(null), exposureSeconds, this.clock.seconds);
    if (lighting !== null) this.lastLighting = lighting;
    return lighting;
  }

  private sceneState(decision: FrameDecision | null): SceneState {
    const probe = decision && decision.probe >= 0 ? decision.probe : -1;
    const maps = probe >= 0 && this.settings.showPreview ? this.pipeline?.capture.probeMaps(probe) : undefined;
    const radiance = maps?.radiance;
    const clipped = maps?.clipped;
    return {
      pipeline: this.pipeline,
      placement: this.placement,
      splitView: this.settings.splitView,
      groundTruth: this.groundTruth,
      diffuse: this.settings.diffuse,
      groundShadow: this.settings.groundShadow,
      preview: radiance ? { radiance: radiance.texture, exposure: this.previewExposure.get(probe) ?? 1, clip: clipped && clipped.clippedTexels > 0 ? { flags: clipped.flags, faceSize: radiance.size } : null } : null,
    };
  }

  // ---- exports ----

  /** The lit probe nearest the placed object (the one lighting it), else the first lit one; null when none is lit. */
  exportProbeId(): number | null {
    const p = this.pipeline;
    if (!p) return null;
    const lit = exportableProbes(p);
    if (lit.length === 0) return null;
    const a = this.placement?.anchor;
    if (!a) return lit[0]!;
    return p.nearestProbes(a[0], a[2], 64).find((d) => lit.includes(d.probe))?.probe ?? lit[0]!;
  }

  /** A lit probe's maps read back, with their units (export/probeSnapshot.ts). */
  snapshotProbe(probe: number): ProbeSnapshot {
    if (!this.pipeline) throw new Error('nothing is being captured');
    return snapshotProbe(this.gl, this.pipeline, probe, exposureScaleOf(this.pipeline, this.measuredExposure));
  }

  /** 'zip': every lit probe, every format, with sidecars; a format: the object's probe in it. */
  async exportLighting(what: 'zip' | ExportFormat): Promise<{ name: string; bytes: Uint8Array }> {
    if (this.gpuLost) throw new Error('the GPU context is lost: export again once it is restored');
    // Work in flight finishes first (a build's IBL runs over several frames, and none come
    // after playback ends), so each probe's radiance and its prefiltered levels are of one build.
    this.pipeline?.capture.finishPendingWork();
    const probe = this.exportProbeId();
    if (probe === null || !this.pipeline) throw new Error('no probe has lighting yet: play the session until the first build');
    if (what !== 'zip') return { name: `lumicap-probe-${probe}.${what}`, bytes: await encodeProbe(this.snapshotProbe(probe), what) };
    const snapshots = exportableProbes(this.pipeline).map((p) => this.snapshotProbe(p));
    return { name: 'lumicap-probes.zip', bytes: await sessionZip(this.source?.label ?? 'session', snapshots) };
  }

  /** The app's GPU context (live AR's layers and the camera shim use the same WebGL context). */
  get gpuContext(): GpuContext {
    return this.gpu;
  }
}
