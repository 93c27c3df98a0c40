// Live AR (WebXR immersive-ar): the XR session's frames drive the app's one pipeline.
// Per XR frame: the viewer pose; the camera image of the first view with a camera
// (XrCamera, the live frame source) through the same capture as a replay's
// (AppController.processLiveFrame); then, for each view, the placed object (or the
// hit-test reticle) drawn into the XR layer over the passthrough camera image.
//   placement: a reticle where the viewer's ray meets a surface; select (a tap) or the
//              overlay's Place button puts the object there (an anchor when available);
//              without hit test, 1 m ahead on the floor (render/placement.ts);
//   light:     WebXR light estimation's SH9 stands in for the static room until a probe is built,
//              and goes to the capture with the reflection cube map and the main light
//              (xrLightEstimation.ts: in the capture's space);
//   recording: optional, streamed to OPFS (LiveRecorder).
import type { AppController } from './appController';
import { type CalibrationState, NO_CALIBRATION } from './calibration';
import type { FrameDecision } from '../core/captureScheduler';
import { CameraReadback } from '../gpu/cameraReadback';
import { multiply } from '../render/cameraMatrices';
import { floorAhead } from '../render/placement';
import { objectProbeHint } from './guidance';
import { ReticleRenderer } from '../render/reticle';
import type { ExposureControl } from '../sources/live/exposureCapability';
import { LiveRecorder, type RecorderStats, type RecordingFile, browserFreeStorageBytes } from '../sources/live/liveRecorder';
import { LIVE_SOURCE, XrCamera } from '../sources/live/xrCamera';
import { XrLightEstimation } from '../sources/live/xrLightEstimation';
import { LIVE_OPTIONAL_FEATURES, explainSessionError } from '../sources/live/xrSupport';

/** The platform estimate changes slowly; re-prefiltering it once a second is plenty. */
const PLATFORM_LIGHT_INTERVAL_MS = 1000;

export interface LiveStatus {
  frames: number;
  cameraFrames: number;
  kept: number;
  rejected: number;
  lastDecision: FrameDecision | null;
  probe: number;
  readyCones: number;
  builtProbes: number;
  placed: boolean;
  hit: boolean;
  lighting: string;
  /** What fills the directions the capture has not seen. */
  fill: string;
  /** The pose-drift correction's state. */
  drift: string;
  /** Where the object's probe lacks data (guidance.ts). */
  hint: string;
  recording: RecorderStats | null;
  user: [number, number];
  object: [number, number] | null;
  probes: Array<{ probe: number; x: number; z: number; built: boolean }>;
  referenceSpace: string;
  /** The grid spacing of the capture, metres (for the overlay's map). */
  spacingMetres: number;
  /** Capture paused: the page or the XR session is hidden (frames then are not the room). */
  paused: boolean;
}

export interface LiveView {
  status(s: LiveStatus): void;
  message(text: string): void;
  ended(reason: string): void;
  /** The recording stopped by itself (storage nearly full, or a failed write); blob: the finished session, null if none could be made. */
  recordingStopped(blob: Blob | null, reason: string): void;
}

/** Frames without any view camera before we conclude camera access is not there. */
const CAMERA_GRACE_FRAMES = 30;

export class LiveArSession {
  private camera: XrCamera;
  private reticle: ReticleRenderer;
  private readback: CameraReadback;
  private hitSource: XRHitTestSource | null = null;
  private lastHitMatrix: Float32Array | null = null;
  private anchor: XRAnchor | null = null;
  private placeRequested = false;
  private recorder: LiveRecorder | null = null;
  private status: LiveStatus;
  private lastStatusAt = 0;
  /** The viewer's last worldFromCamera orientation (x, y, z, w), for the guidance hint. */
  private viewOrientation: [number, number, number, number] = [0, 0, 0, 1];
  private ended = false;
  private light: XrLightEstimation | null = null;
  private lastPlatformLightAt = -Infinity;
  private readonly unsubscribe: () => void;

  private constructor(
    private readonly app: AppController,
    private readonly session: XRSession,
    private readonly space: XRReferenceSpace,
    spaceType: string,
    private readonly view: LiveView,
    readonly exposureControl: ExposureControl | null,
    calibration: CalibrationState,
  ) {
    const pipeline = app.beginLive(LIVE_SOURCE, calibration);
    const gpu = app.gpuContext;
    this.camera = new XrCamera(session, gpu.gl);
    this.reticle = new ReticleRenderer(gpu);
    this.readback = new CameraReadback(gpu.gl);
    this.unsubscribe = app.on('gpu-restored', this.onGpuRestored);
    this.status = {
      frames: 0, cameraFrames: 0, kept: 0, rejected: 0, lastDecision: null, probe: -1, readyCones: 0, builtProbes: 0, placed: false, hit: false,
      lighting: 'static neutral environment', fill: pipeline.capture.fillDescription, drift: pipeline.capture.driftDescription, hint: 'place the object first', recording: null, user: [0, 0], object: null, probes: [], referenceSpace: spaceType,
      spacingMetres: pipeline.capture.scheduler.config.spacingMetres,
      paused: false,
    };
  }

  /**
   * Requests the session and starts it; throws with a user-facing message on failure.
   * recordTo: a file to record into from the very first frame (else Record starts it later).
   */
  static async start(app: AppController, overlay: HTMLElement, view: LiveView, exposureControl: ExposureControl | null, recordTo: RecordingFile | null = null, calibration: CalibrationState = NO_CALIBRATION): Promise<LiveArSession> {
    const xr = navigator.xr;
    if (!xr) throw new Error('This browser has no WebXR (navigator.xr is missing).');
    let session: XRSession;
    try {
      session = await xr.requestSession('immersive-ar', { optionalFeatures: [...LIVE_OPTIONAL_FEATURES], domOverlay: { root: overlay } });
    } catch (e) {
      throw new Error(explainSessionError(e));
    }
    try {
      const gl = app.gl;
      await (gl as WebGL2RenderingContext & { makeXRCompatible(): Promise<void> }).makeXRCompatible();
      session.updateRenderState({ baseLayer: new XRWebGLLayer(session, gl, { alpha: true, depth: true, antialias: false }) });
      let space: XRReferenceSpace;
      let spaceType = 'local-floor';
      try {
        space = await session.requestReferenceSpace('local-floor');
      } catch {
        space = await session.requestReferenceSpace('local');
        spaceType = 'local';
      }
      const live = new LiveArSession(app, session, space, spaceType, view, exposureControl, calibration);
      if (recordTo) live.startRecording(recordTo, `live AR: ${navigator.userAgent}`);
      await live.setUp();
      return live;
    } catch (e) {
      await session.end().catch(() => {});
      throw new Error(`AR started but could not be set up: ${(e as Error).message}`);
    }
  }

  private async setUp(): Promise<void> {
    const session = this.session;
    if (session.requestHitTestSource) {
      try {
        const viewer = await session.requestReferenceSpace('viewer');
        this.hitSource = (await session.requestHitTestSource({ space: viewer })) ?? null;
      } catch {
        this.hitSource = null;
      }
    }
    // null where light-estimation is not offered or not granted: the static room until a probe is built.
    this.light = await XrLightEstimation.request(session, this.app.gpuContext.gl);
    if (!this.hitSource) this.view.message('No hit test here: the object is placed 1 m ahead on the floor instead of on a tapped surface.');
    session.addEventListener('select', () => this.requestPlace());
    session.addEventListener('end', () => this.onEnd('the AR session ended'));
    // Hidden (another app in front, the screen off, a system dialog): nothing is captured
    // or recorded until it is shown again; what was captured stays.
    session.addEventListener('visibilitychange', this.onVisibility);
    document.addEventListener('visibilitychange', this.onVisibility);
    session.requestAnimationFrame(this.onXrFrame);
  }

  /** Places the object at the reticle on the next frame (select event or the overlay's button). */
  requestPlace(): void {
    this.placeRequested = true;
  }

  startRecording(file: RecordingFile, description: string): void {
    if (this.recorder) return;
    this.recorder = new LiveRecorder(
      file,
      (intrinsics) => ({
        createdBy: 'lumicap live AR recorder 0.1',
        createdAt: new Date().toISOString(),
        device: {
          description,
          capabilities: { ...LIVE_SOURCE.capabilities },
          ...(this.exposureControl ? { exposureControl: this.exposureControl } : {}),
        },
        intrinsics,
        cameraResponse: null,
      }),
      this.readback,
      {
        freeBytes: browserFreeStorageBytes,
        full: (free) => void this.finishRecordingEarly(`the device's storage is nearly full (${(free / 2 ** 20).toFixed(0)} MB left)`),
      },
    );
  }

  /** Finishes the file now (a valid session up to its last complete frame); capture goes on. */
  private async finishRecordingEarly(why: string): Promise<void> {
    const frames = this.recorder?.stats.frames ?? 0;
    try {
      const blob = await this.stopRecording();
      this.view.recordingStopped(blob, `Recording stopped after ${frames} frames: ${why}. The file is a complete session; capture goes on.`);
    } catch (e) {
      this.view.recordingStopped(null, `Recording stopped: ${why}, and the file could not be finished (${(e as Error).message}); capture goes on.`);
    }
  }

  async stopRecording(): Promise<Blob | null> {
    const r = this.recorder;
    this.recorder = null;
    if (!r) return null;
    return (await r.stop()).blob;
  }

  get recording(): boolean {
    return this.recorder !== null;
  }

  async end(): Promise<void> {
    if (!this.ended) await this.session.end().catch(() => {});
  }

  /** The latest status (the overlay gets it a few times a second; tests read it). */
  get latestStatus(): LiveStatus {
    return { ...this.status };
  }

  /** After a lost context: a new XR layer and camera binding on the restored context; the app restored the rest. */
  private readonly onGpuRestored = (): void => {
    if (this.ended) return;
    const gpu = this.app.gpuContext;
    this.session.updateRenderState({ baseLayer: new XRWebGLLayer(this.session, gpu.gl, { alpha: true, depth: true, antialias: false }) });
    this.camera.rebind(gpu.gl);
    this.light?.rebind(gpu.gl);
    this.reticle = new ReticleRenderer(gpu);
    this.readback = new CameraReadback(gpu.gl);
    if (this.recorder) this.recorder.readback = this.readback;
  };

  private readonly onVisibility = (): void => {
    const hidden = this.session.visibilityState === 'hidden' || document.visibilityState === 'hidden';
    if (hidden === this.status.paused) return;
    this.status.paused = hidden;
    this.view.message(hidden ? 'Paused while hidden: capture and recording resume when AR is shown again (nothing captured is lost).' : '');
  };

  private onEnd(reason: string): void {
    if (this.ended) return;
    this.ended = true;
    this.unsubscribe();
    document.removeEventListener('visibilitychange', this.onVisibility);
    this.hitSource?.cancel();
    this.reticle.dispose();
    this.readback.dispose();
    this.view.ended(reason);
  }

  private readonly onXrFrame = (time: number, frame: XRFrame): void => {
    if (this.ended) return;
    this.session.requestAnimationFrame(this.onXrFrame);
    if (this.app.gpuState.lost) return; // until the context is restored
    const gl = this.app.gl;
    const layer = this.session.renderState.baseLayer;
    const pose = frame.getViewerPose(this.space);
    if (!layer) return;
    gl.bindFramebuffer(gl.FRAMEBUFFER, layer.framebuffer);
    gl.clearColor(0, 0, 0, 0);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    if (!pose) {
      this.publish(time, 'tracking lost: move the phone slowly');
      return;
    }
    this.status.frames++;
    this.app.tick(time / 1000);
    this.updatePlatformLight(time, frame);
    this.updateHit(frame);
    this.updateAnchor(frame);
    this.captureCamera(time, pose.views);
    let lighting = this.status.lighting;
    for (const view of pose.views) {
      const vp = layer.getViewport(view);
      if (!vp || vp.width === 0 || vp.height === 0) continue;
      gl.bindFramebuffer(gl.FRAMEBUFFER, layer.framebuffer);
      gl.viewport(vp.x, vp.y, vp.width, vp.height);
      const clipFromWorld = multiply(new Float32Array(view.projectionMatrix), new Float32Array(view.transform.inverse.matrix));
      const p = view.transform.position;
      if (this.status.placed) {
        // Exposed like this frame's camera image (its exposure estimated from the pixels).
        lighting = this.app.drawObjectForView({ clipFromWorld, cameraPosition: [p.x, p.y, p.z] }, this.app.capture?.capture.frameExposureSeconds ?? 1) ?? 'no object placed';
      } else if (this.lastHitMatrix) {
        this.reticle.draw(clipFromWorld, this.lastHitMatrix);
      }
    }
    const p = pose.transform.position;
    this.status.user = [p.x, p.z];
    const q = pose.transform.orientation;
    this.viewOrientation = [q.x, q.y, q.z, q.w];
    if (this.status.frames === CAMERA_GRACE_FRAMES && this.status.cameraFrames === 0) {
      this.view.message('Camera access is not available (WebXR raw camera access): lumicap cannot capture the room\'s light. Enable it in chrome://flags ("WebXR Incubations") or use the replay/synthetic demo.');
    }
    this.publish(time, lighting);
  };

  /** The camera image of this XR frame through the app's capture (and the recorder). */
  private captureCamera(time: number, views: readonly XRView[]): void {
    if (this.status.paused) return;
    const f = this.camera.frame(time, views);
    if (!f) return;
    const d = this.app.processLiveFrame(f);
    this.status.cameraFrames++;
    this.status.lastDecision = d;
    if (d.status !== 0) {
      this.status.rejected++; // a bad pose (NaN, non-unit) or time going back: the core said why
      return;
    }
    if (d.keep) this.status.kept++;
    this.status.probe = d.probe;
    try {
      this.recorder?.offer(f, d.keep);
    } catch (e) {
      // A failed write (the stream is then errored: its file cannot be committed).
      this.recorder = null;
      this.view.recordingStopped(null, `Recording failed: ${(e as Error).message}; the partial file is not a session. Capture goes on.`);
    }
  }

  private updatePlatformLight(time: number, frame: XRFrame): void {
    if (!this.light || time - this.lastPlatformLightAt < PLATFORM_LIGHT_INTERVAL_MS) return;
    const estimate = this.light.estimate(frame, this.space);
    if (!estimate) return;
    this.lastPlatformLightAt = time;
    this.app.setPlatformLight(estimate, this.light.takeReflection());
  }

  private updateHit(frame: XRFrame): void {
    if (!this.hitSource) return;
    const hit = frame.getHitTestResults(this.hitSource)[0] ?? null;
    const p = hit?.getPose(this.space);
    this.lastHitMatrix = p ? new Float32Array(p.transform.matrix) : null;
    this.status.hit = this.lastHitMatrix !== null;
    if (this.placeRequested && this.lastHitMatrix) {
      this.placeRequested = false;
      const m = this.lastHitMatrix;
      this.place([m[12]!, m[13]!, m[14]!]);
      // An anchor keeps the object where it was put as tracking refines the map.
      hit?.createAnchor?.().then((a) => (this.anchor = a)).catch(() => {});
    }
  }

  private updateAnchor(frame: XRFrame): void {
    if (this.placeRequested && !this.hitSource) {
      // No hit test: 1 m ahead of the viewer, on the floor.
      this.placeRequested = false;
      const pose = frame.getViewerPose(this.space);
      if (pose) {
        const t = pose.transform;
        const ahead = floorAhead({ position: [t.position.x, t.position.y, t.position.z], orientation: [t.orientation.x, t.orientation.y, t.orientation.z, t.orientation.w] });
        this.place(ahead.anchor);
      }
    }
    if (!this.anchor) return;
    const p = frame.getPose(this.anchor.anchorSpace, this.space);
    if (p) this.app.place([p.transform.position.x, p.transform.position.y, p.transform.position.z]);
  }

  private place(at: [number, number, number]): void {
    this.app.place(at);
    this.status.placed = true;
    this.status.object = [at[0], at[2]];
  }

  private publish(time: number, lighting: string): void {
    this.status.lighting = lighting;
    if (time - this.lastStatusAt < 200) return;
    this.lastStatusAt = time;
    const pipeline = this.app.capture;
    if (!pipeline) return;
    const s = pipeline.capture.scheduler;
    const info = this.status.probe >= 0 ? s.probeInfo(this.status.probe) : null;
    this.status.readyCones = info?.readyCones ?? 0;
    const built = new Set(pipeline.litProbes());
    this.status.builtProbes = built.size;
    const [ux, uz] = this.status.user;
    this.status.probes = s.nearestProbes(ux, uz, 16).map((p) => {
      const c = s.probeInfo(p.probe);
      return { probe: p.probe, x: c?.centre[0] ?? ux, z: c?.centre[2] ?? uz, built: built.has(p.probe) };
    });
    this.status.recording = this.recorder?.stats ?? null;
    this.status.fill = pipeline.capture.fillDescription;
    this.status.drift = pipeline.capture.driftDescription;
    const object = this.status.object;
    this.status.hint = objectProbeHint(pipeline, object ? [object[0], 0, object[1]] : null, this.viewOrientation);
    this.view.status({ ...this.status });
  }
}
