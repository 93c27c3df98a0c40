// The app's data flow: source -> core decision -> GPU capture -> (IBL: a later issue) ->
// rendering. Owns the canvas passes, the capture engine and the player.
import type { FrameDecision } from './core/captureScheduler';
import type { GltfSceneData, LumicapCoreModule } from './core/lumicap_core';
import { CaptureEngine, type CaptureOptions } from './capture/captureEngine';
import { createForwardResponseTexture } from './capture/inverseResponseTexture';
import { quatRotate } from './common/quat';
import { probeGpu } from './gpu/capabilities';
import { EquirectToCubePass } from './gpu/passes/equirectToCube';
import { createCubeTarget, disposeTarget } from './gpu/targets';
import { IblProcessor, type ProbeLighting } from './ibl/iblProcessor';
import { decodeHdr } from './sources/synthetic/panorama';
import { CameraBackdropPass } from './render/cameraBackdrop';
import { type Mat4, cameraFromWorld, clipFromCamera, multiply, scaleTranslate } from './render/cameraMatrices';
import { CubePreviewPass } from './render/cubePreview';
import { loadGltfAsset } from './render/gltfAsset';
import { type DiffuseSource, ObjectRenderer } from './render/objectRenderer';
import { SceneLighting } from './render/sceneLighting';
import type { Frame } from './sources/frame';
import type { FrameSource } from './sources/frameSource';
import { type PlaybackSpeed, SessionPlayer } from './sources/sessionPlayer';

export interface AppView {
  frame(frame: Frame, count: number): void;
  capture(engine: CaptureEngine, decision: FrameDecision): void;
  source(source: FrameSource, player: SessionPlayer): void;
  playing(isPlaying: boolean, ended: boolean): void;
  error(message: string): void;
  lighting?(description: string): void;
}

/** Height of the placed object, metres. */
export const OBJECT_HEIGHT_METRES = 0.35;

export class AppController {
  // GPU resources: made again by restoreGpu() after a lost WebGL context.
  private backdrop!: CameraBackdropPass;
  private preview!: CubePreviewPass;
  private player: SessionPlayer | null = null;
  private engine: CaptureEngine | null = null;
  private previewExposure = new Map<number, number>();
  private ibl!: IblProcessor;
  sceneLighting!: SceneLighting;
  objects!: ObjectRenderer;
  /** The loaded object's data, kept to upload it again after a lost context. */
  private model: GltfSceneData | null = null;
  /** True between a lost WebGL context and its restoration. */
  gpuLost = false;
  /** Run after a lost context is restored and the app's GPU state is back (live AR's layer). */
  readonly onGpuRestored: Array<() => void> = [];
  /** Lost-and-restored contexts so far (tests, the UI). */
  gpuRestores = 0;
  private forwardResponse: WebGLTexture | null = null;
  /** Where the object stands (world, metres): set from the first frame unless given. */
  anchor: [number, number, number] | null = null;
  private anchorFromUrl = false;
  framesShown = 0;
  showPreview = true;
  /** A second copy of the object, beside the first, lit by the ground-truth panorama (synthetic sessions). */
  splitView = false;
  /** false: frames are shown and the object lit, but nothing is captured (?capture=off). */
  captureEnabled = true;
  /** performance.now() of every frame shown since the source was opened (bench). */
  readonly frameClock: number[] = [];
  /** Diffuse from the irradiance cube (default) or SH9 (?diffuse=sh9). */
  diffuse: DiffuseSource = 'irradiance-cube';
  /** Horizontal unit vector to the right of the first view: where the ground-truth copy stands. */
  private anchorRight: [number, number, number] = [1, 0, 0];
  private groundTruth: { lighting: ProbeLighting; scale: number; name: string } | null = null;

  constructor(
    readonly gl: WebGL2RenderingContext,
    private readonly core: LumicapCoreModule,
    private readonly view: AppView,
    public captureOptions: Partial<CaptureOptions> = {},
  ) {
    this.createGpu();
    // A lost context (GPU reset, too many contexts, WEBGL_lose_context) is restored: the
    // page keeps running, playback pauses, and restoreGpu() rebuilds everything.
    const canvas = gl.canvas as HTMLCanvasElement;
    canvas.addEventListener?.('webglcontextlost', (e) => {
      e.preventDefault(); // asks the browser to restore the context
      this.gpuLost = true;
      this.resumeAfterRestore = this.player?.isPlaying ?? false;
      this.player?.pause();
      this.view.error('The GPU context was lost; restoring it (captured probes are kept)…');
    });
    canvas.addEventListener?.('webglcontextrestored', () => {
      this.restoreGpu().catch((err: Error) => this.view.error(`could not restore the GPU state: ${err.message}`));
    });
  }

  private resumeAfterRestore = false;

  private createGpu(): void {
    const gl = this.gl;
    const mode = this.sceneLighting?.mode ?? 'captured';
    this.backdrop = new CameraBackdropPass(gl);
    this.preview = new CubePreviewPass(gl);
    this.ibl = new IblProcessor(gl);
    this.sceneLighting = new SceneLighting(gl, this.ibl);
    this.sceneLighting.mode = mode;
    this.objects = new ObjectRenderer(gl);
  }

  /** Everything on the GPU made again; built probe maps come back from their CPU copies. */
  private async restoreGpu(): Promise<void> {
    const gl = this.gl;
    // Extensions belong to the context: the float render targets need them enabled again.
    const gpu = probeGpu(gl);
    if (gpu.missing.length > 0) throw new Error(`the restored context lacks ${gpu.missing.join(', ')}`);
    this.createGpu();
    if (this.model) await this.objects.setModel(this.model);
    const source = this.player?.source ?? null;
    this.forwardResponse = createForwardResponseTexture(gl, source?.cameraResponse ?? null);
    this.engine?.restoreGpu(gl);
    source?.restoreGpu?.(gl);
    this.groundTruth = null;
    if (source) void this.loadGroundTruth(source);
    this.gpuLost = false;
    this.gpuRestores++;
    this.view.error('');
    for (const f of this.onGpuRestored) f();
    if (this.resumeAfterRestore) this.player?.play();
  }

  /** Loads the glTF object to place (errors are the caller's to show). */
  async loadModel(url: string): Promise<void> {
    const model = await loadGltfAsset(this.core, url);
    await this.objects.setModel(model);
    this.model = model;
  }

  setAnchor(anchor: [number, number, number]): void {
    this.anchor = anchor;
    this.anchorFromUrl = true;
  }

  get currentPlayer(): SessionPlayer | null {
    return this.player;
  }
  get capture(): CaptureEngine | null {
    return this.engine;
  }

  /** Restarts the current source from its first frame with the current capture options. */
  reopen(speed: PlaybackSpeed): void {
    const source = this.player?.source;
    if (!source) return;
    this.player!.pause();
    this.player = null;
    this.open(source, { speed });
  }

  /** Switches to a new source; the previous one is stopped and released. */
  open(source: FrameSource, { autoplay = true, speed = 1 as PlaybackSpeed } = {}): void {
    this.player?.pause();
    if (this.player && this.player.source !== source) this.player.source.dispose();
    this.engine?.dispose();
    this.engine = new CaptureEngine(this.gl, this.core, source.cameraResponse, this.captureOptions);
    if (this.forwardResponse) this.gl.deleteTexture(this.forwardResponse);
    this.forwardResponse = createForwardResponseTexture(this.gl, source.cameraResponse);
    this.sceneLighting.reset();
    this.lastCapturedSeconds = -Infinity;
    void this.loadGroundTruth(source);
    if (!this.anchorFromUrl) this.anchor = null;
    this.previewExposure.clear();
    this.framesShown = 0;
    this.frameClock.length = 0;
    const player = new SessionPlayer(source, {
      frame: (f) => this.onFrame(f, source),
      ended: () => this.view.playing(false, true),
      error: (e) => {
        this.view.error(e.message);
        this.view.playing(false, false);
      },
    });
    player.speed = speed;
    this.player = player;
    this.view.source(source, player);
    if (autoplay) {
      player.play();
      this.view.playing(true, false);
    } else {
      void player.seek(0);
    }
  }

  private lastCapturedSeconds = -Infinity;

  private onFrame(frame: Frame, source: FrameSource): void {
    if (this.gpuLost) return; // playback is paused; a frame decoded just before the loss is dropped
    const engine = this.engine!;
    const buildsBefore = engine.completedBuilds.length;
    this.frameClock.push(performance.now());
    // After a seek back or a loop, frames already captured are shown but not fed to the
    // core again (it requires time order); capture resumes past the latest one.
    if (!this.captureEnabled || frame.timestampSeconds < this.lastCapturedSeconds) {
      this.backdrop.upload(frame.image);
      this.backdrop.draw();
      this.drawObject(frame);
      this.framesShown++;
      this.view.frame(frame, source.frameCount);
      return;
    }
    this.lastCapturedSeconds = frame.timestampSeconds;
    const decision = engine.onFrame(frame, source.capabilities);
    if (engine.completedBuilds.length > buildsBefore) {
      // Tone-map the debug view around the new map's ambient level (18% grey).
      const a = engine.lastAmbient();
      const lum = 0.2126 * a[0] + 0.7152 * a[1] + 0.0722 * a[2];
      this.previewExposure.set(engine.completedBuilds[engine.completedBuilds.length - 1]!.probe, lum > 0 ? 0.18 / lum : 1);
    }
    this.backdrop.upload(frame.image);
    this.backdrop.draw();
    this.drawObject(frame);
    this.drawPreview(decision.probe);
    this.framesShown++;
    this.view.frame(frame, source.frameCount);
    this.view.capture(engine, decision);
  }

  /** Ground-truth lighting for the split view: the session's own panorama, prefiltered. */
  private async loadGroundTruth(source: FrameSource): Promise<void> {
    if (this.groundTruth) this.ibl.release(this.groundTruth.lighting), (this.groundTruth = null);
    const gt = source.groundTruthPanorama;
    if (!gt) return;
    try {
      const r = await fetch(`data/hdri/${gt.name}`);
      if (!r.ok) return;
      const pano = decodeHdr(new Uint8Array(await r.arrayBuffer()));
      const cube = createCubeTarget(this.gl, 64, this.gl.RGBA16F, 'ground truth', 7);
      const pass = new EquirectToCubePass(this.gl, pano);
      pass.run(cube);
      pass.dispose();
      // Captured radiance is in units of radiance x radianceScale (x ISO/100, 1 here).
      this.groundTruth = { lighting: this.ibl.process(cube, null), scale: gt.radianceScale, name: gt.name };
      disposeTarget(this.gl, cube);
    } catch {
      this.groundTruth = null; // no split view for this session
    }
  }

  get hasGroundTruth(): boolean {
    return this.groundTruth !== null;
  }

  /**
   * Live AR: a fresh capture engine for a camera whose response and exposure WebXR does
   * not give (sRGB assumed, relative radiance), replacing any replay.
   */
  beginLive(): CaptureEngine {
    this.player?.pause();
    this.player?.source.dispose();
    this.player = null;
    this.engine?.dispose();
    this.engine = new CaptureEngine(this.gl, this.core, null, this.captureOptions);
    if (this.forwardResponse) this.gl.deleteTexture(this.forwardResponse);
    this.forwardResponse = createForwardResponseTexture(this.gl, null);
    this.sceneLighting.reset();
    if (!this.anchorFromUrl) this.anchor = null;
    this.framesShown = 0;
    this.frameClock.length = 0;
    return this.engine;
  }

  /**
   * Live AR: the object at its anchor with one XR view's matrices, into the framebuffer
   * and viewport the caller bound (the XR layer's); returns which light it got.
   */
  drawObjectForView(clipFromWorld: Mat4, cameraPosition: readonly number[], exposureSeconds: number): string {
    if (!this.objects.loaded || !this.forwardResponse || !this.anchor) return 'no object placed';
    const choice = this.sceneLighting.choose(this.engine, this.anchor, exposureSeconds, performance.now() / 1000);
    this.objects.draw({
      clipFromWorld, cameraPosition, worldFromObject: this.objectTransform(this.anchor), a: choice.a, b: choice.b, mixB: choice.mixB,
      brdfLut: this.ibl.brdfLut, forwardResponse: this.forwardResponse, exposureSeconds, diffuse: this.diffuse,
    });
    return choice.description;
  }

  /** Scales the object to OBJECT_HEIGHT_METRES and stands it on the anchor. */
  private objectTransform(a: readonly number[]): Mat4 {
    const lo = this.objects.boundsMin;
    const hi = this.objects.boundsMax;
    const s = OBJECT_HEIGHT_METRES / Math.max(hi[1]! - lo[1]!, 1e-6);
    return scaleTranslate(s, [a[0]! - s * (lo[0]! + hi[0]!) / 2, a[1]! - s * lo[1]!, a[2]! - s * (lo[2]! + hi[2]!) / 2]);
  }

  /** The glTF object at its anchor, lit by the probe(s) there, over the camera image. */
  private drawObject(frame: Frame): void {
    if (!this.objects.loaded || !this.forwardResponse) return;
    // The default anchor: on the floor (local-floor y = 0), 1 m ahead of the first pose.
    if (!this.anchor) {
      const f = quatRotate(frame.worldFromCamera.orientation, [0, 0, -1]);
      const len = Math.hypot(f[0], f[2]) || 1;
      const p = frame.worldFromCamera.position;
      this.anchor = [p[0] + f[0] / len, 0, p[2] + f[2] / len];
      this.anchorRight = [-f[2] / len, 0, f[0] / len];
    }
    const lo = this.objects.boundsMin;
    const hi = this.objects.boundsMax;
    const s = OBJECT_HEIGHT_METRES / Math.max(hi[1]! - lo[1]!, 1e-6);
    const a = this.anchor;
    const worldFromObject = this.objectTransform(a);
    const exposure = frame.exposure.source === 'unknown' || !(frame.exposure.seconds > 0) ? 1 : frame.exposure.seconds;
    const choice = this.sceneLighting.choose(this.engine, a, exposure, performance.now() / 1000);
    const gl = this.gl;
    const [x, y, w, h] = this.backdrop.imageRect();
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(x, y, w, h);
    const common = {
      clipFromWorld: multiply(clipFromCamera(frame.intrinsics), cameraFromWorld(frame.worldFromCamera)),
      cameraPosition: frame.worldFromCamera.position,
      worldFromObject,
      brdfLut: this.ibl.brdfLut,
      forwardResponse: this.forwardResponse,
      exposureSeconds: exposure,
      diffuse: this.diffuse,
    };
    const split = this.splitView && this.groundTruth;
    this.objects.draw({ ...common, a: choice.a, b: choice.b, mixB: choice.mixB });
    if (split) {
      // The same object 1.5 object-heights to the right, under the true light of the scene.
      const truth = { lighting: this.groundTruth!.lighting, scale: this.groundTruth!.scale };
      const o = 1.5 * OBJECT_HEIGHT_METRES;
      const r = this.anchorRight;
      const beside = scaleTranslate(s, [a[0] + o * r[0] - s * (lo[0]! + hi[0]!) / 2, a[1] - s * lo[1]!, a[2] + o * r[2] - s * (lo[2]! + hi[2]!) / 2]);
      this.objects.draw({ ...common, worldFromObject: beside, a: truth, b: truth, mixB: 0, keepDepth: true });
    }
    this.view.lighting?.(split ? `left: ${choice.description}; right: ground truth (${this.groundTruth!.name})` : choice.description);
  }

  /** The debug cross of the current probe's radiance map, bottom-right of the canvas. */
  private drawPreview(probe: number): void {
    const maps = probe >= 0 ? this.engine?.probeMaps(probe) : undefined;
    if (!this.showPreview || !maps?.radiance) return;
    const w = Math.round(this.gl.drawingBufferWidth * 0.4);
    const h = Math.round((w * 3) / 4);
    this.preview.draw(maps.radiance.texture, [this.gl.drawingBufferWidth - w, 0, w, h], this.previewExposure.get(probe) ?? 1);
  }
}
