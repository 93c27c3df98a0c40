// lumicap as a library: capture HDR environment lighting from a frame source and get each
// probe's lighting, without the app's page. One Lumicap per WebGL2 context: its own
// (an offscreen canvas) or one it shares with a renderer (three.js: renderer.getContext(),
// with `sharedContext` resetting the renderer's state cache around lumicap's GPU work).
//
//   const lumicap = await Lumicap.create();
//   const source = await lumicap.openSession('session.zip');
//   lumicap.on('lighting', (e) => ...);     // a probe's lighting was published or refreshed
//   lumicap.play(source);
//
// Data flow is the app's: source -> core decision -> GPU capture -> IBL (ProbePipeline).
import type { CaptureOptions } from '../capture/captureOptions';
import { loadBrowserCore } from '../core/browserCore';
import type { LumicapCoreModule } from '../core/lumicap_core';
import { type ExportFormat, encodeProbe, sessionZip } from '../export/probeExport';
import { type ProbeSnapshot, exportableProbes, exposureScaleOf, snapshotProbe } from '../export/probeSnapshot';
import { probeGpu } from '../gpu/capabilities';
import { GpuContext } from '../gpu/gpuContext';
import { IblProcessor } from '../ibl/iblProcessor';
import { ProbePipeline } from '../ibl/probePipeline';
import { type PreviewMaterial, ProbePreview } from '../render/probePreview';
import { decodeWithBrowser } from '../sources/browserImageCodec';
import type { Frame, SourceCapabilities } from '../sources/frame';
import type { FrameSource, SourceInfo } from '../sources/frameSource';
import { ReplaySource } from '../sources/replaySource';
import { type PlaybackSpeed, SessionPlayer } from '../sources/sessionPlayer';

export type { CaptureOptions } from '../capture/captureOptions';
export type { ExportFormat } from '../export/probeExport';
export type { ProbeSnapshot } from '../export/probeSnapshot';
export type { PreviewMaterial } from '../render/probePreview';
export { PREVIEW_CAMERA, previewSphereCentre } from '../render/probePreview';
export type { Frame, SourceCapabilities } from '../sources/frame';
export type { FrameSource, SourceInfo } from '../sources/frameSource';

export interface LumicapOptions {
  /** The WebGL2 context to work in; default: lumicap's own, on an offscreen canvas. */
  gl?: WebGL2RenderingContext;
  /**
   * When `gl` is shared with a renderer that caches GL state (three.js): called before and
   * after each piece of lumicap's GPU work (three.js: () => renderer.resetState()).
   */
  sharedContext?: () => void;
  /** Capture settings (face size, memory budget, fill method, ...); the app's defaults otherwise. */
  capture?: Partial<CaptureOptions>;
}

export interface LightingEvent {
  probe: number;
  /** Builds of this probe so far (1: its first lighting). */
  builds: number;
}

export interface LumicapEvents {
  /** A probe's lighting was published (its first build's IBL done) or refreshed (a rebuild). */
  lighting: LightingEvent;
  /** A frame went through the capture. */
  frame: { index: number; timestampSeconds: number };
  /** Playback ended (not looping). */
  ended: Record<string, never>;
  error: { message: string };
}

type Listener<K extends keyof LumicapEvents> = (event: LumicapEvents[K]) => void;

function ownContext(): WebGL2RenderingContext {
  const canvas = typeof OffscreenCanvas !== 'undefined' ? new OffscreenCanvas(1, 1) : document.createElement('canvas');
  const gl = canvas.getContext('webgl2', { antialias: false, premultipliedAlpha: false }) as WebGL2RenderingContext | null;
  if (!gl) throw new Error('lumicap needs WebGL2, which this browser does not offer');
  return gl;
}

export class Lumicap {
  readonly gl: WebGL2RenderingContext;
  private readonly gpu: GpuContext;
  private readonly ibl: IblProcessor;
  private current: { pipeline: ProbePipeline; source: SourceInfo; player: SessionPlayer | null } | null = null;
  private readonly listeners = new Map<keyof LumicapEvents, Set<Listener<never>>>();
  private measuredExposure = false;
  private disposed = false;
  private preview: { key: string; preview: ProbePreview } | null = null;

  private constructor(
    private readonly core: LumicapCoreModule,
    gl: WebGL2RenderingContext,
    private readonly options: LumicapOptions,
  ) {
    this.gl = gl;
    // The app's requirement, one list (gpu/capabilities.ts): float targets, blended and filtered.
    const gpu = probeGpu(gl);
    if (gpu.missing.length > 0) throw new Error(`lumicap needs the WebGL2 extensions ${gpu.missing.join(', ')} (float render targets, blended and filtered), which this GPU does not offer`);
    this.gpu = this.gpuWork(() => new GpuContext(gl));
    this.ibl = this.gpuWork(() => new IblProcessor(this.gpu));
  }

  /** Loads the wasm core (once per page) and sets up the GPU side. */
  static async create(options: LumicapOptions = {}): Promise<Lumicap> {
    const core = await loadBrowserCore();
    return new Lumicap(core.module, options.gl ?? ownContext(), options);
  }

  private gpuWork<T>(work: () => T): T {
    this.options.sharedContext?.();
    try {
      return work();
    } finally {
      this.options.sharedContext?.();
    }
  }

  on<K extends keyof LumicapEvents>(event: K, listener: Listener<K>): () => void {
    let set = this.listeners.get(event);
    if (!set) this.listeners.set(event, (set = new Set()));
    set.add(listener as Listener<never>);
    return () => set.delete(listener as Listener<never>);
  }

  private emit<K extends keyof LumicapEvents>(event: K, payload: LumicapEvents[K]): void {
    for (const l of this.listeners.get(event) ?? []) (l as Listener<K>)(payload);
  }

  /** A recorded session (lumicap's zip format, web/src/sources/session-format-v1.md) from a URL or a file. */
  openSession(from: string | Blob): Promise<FrameSource> {
    return typeof from === 'string' ? ReplaySource.fromUrl(from, decodeWithBrowser) : ReplaySource.fromFile(from, decodeWithBrowser);
  }

  /** Starts a fresh capture for a source (any earlier capture and its probes are dropped). */
  begin(source: SourceInfo): ProbePipeline {
    this.stop();
    const pipeline = this.gpuWork(() => new ProbePipeline(this.gpu, this.core, this.ibl, source.cameraResponse, this.options.capture));
    pipeline.onLightingPublished = (probe) => this.emit('lighting', { probe, builds: pipeline.capture.probeMaps(probe)?.builds ?? 0 });
    this.current = { pipeline, source, player: null };
    this.measuredExposure = false;
    return pipeline;
  }

  /** One frame of a source you drive yourself (begin() first): the core's decision and the GPU capture. */
  feed(frame: Frame, capabilities: SourceCapabilities = this.current?.source.capabilities ?? { canSetExposure: false, knowsResponse: false }): void {
    if (!this.current) throw new Error('no capture is running: call begin(source) or play(source) first');
    if (frame.exposure.source !== 'unknown' && frame.exposure.seconds > 0) this.measuredExposure = true;
    const pipeline = this.current.pipeline;
    this.gpuWork(() => pipeline.onFrame(frame, capabilities));
    this.emit('frame', { index: frame.index, timestampSeconds: frame.timestampSeconds });
  }

  /** Plays a recorded or synthetic source through the capture (speed 'max': as fast as the capture takes frames). */
  play(source: FrameSource, { speed = 'max' as PlaybackSpeed, loop = false } = {}): SessionPlayer {
    this.begin(source);
    const player = new SessionPlayer(source, {
      frame: (f) => this.feed(f, source.capabilities),
      ended: () => this.emit('ended', {}),
      error: (e) => this.emit('error', { message: e.message }),
    });
    player.speed = speed;
    player.loop = loop;
    this.current!.player = player;
    player.play();
    return player;
  }

  /** Resolves when the playing source has ended (rejects on a playback error). */
  finished(): Promise<void> {
    return new Promise((resolve, reject) => {
      if (!this.current?.player || !this.current.player.isPlaying) return resolve();
      const offEnd = this.on('ended', () => (offEnd(), offError(), resolve()));
      const offError = this.on('error', (e) => (offEnd(), offError(), reject(new Error(e.message))));
    });
  }

  /** The capture in progress (advanced use: its probes, options, scheduler). */
  get pipeline(): ProbePipeline | null {
    return this.current?.pipeline ?? null;
  }

  /** Probes with published lighting. */
  litProbes(): number[] {
    return this.current ? exportableProbes(this.current.pipeline) : [];
  }

  /** The lit probe whose centre is nearest a world position (metres, horizontal distance), or null. */
  nearestLitProbe(x: number, z: number): number | null {
    const p = this.current?.pipeline;
    if (!p) return null;
    const lit = new Set(this.litProbes());
    return p.nearestProbes(x, z, 64).find((d) => lit.has(d.probe))?.probe ?? null;
  }

  /** A lit probe's lighting on the CPU: radiance cube with coverage, prefiltered chain, units. */
  readProbe(probe: number): ProbeSnapshot {
    const c = this.current;
    if (!c) throw new Error('no capture is running');
    return this.gpuWork(() => snapshotProbe(this.gl, c.pipeline, probe, exposureScaleOf(c.pipeline, this.measuredExposure)));
  }

  /**
   * Runs the capture's work in flight to the end now (due builds and their IBL, which
   * otherwise take a share of each frame): a stall, for the end of a source or an export.
   */
  finishPendingWork(): void {
    const p = this.current?.pipeline;
    if (p) this.gpuWork(() => p.capture.finishPendingWork());
  }

  /**
   * One probe as a file: 'hdr' (Radiance), 'exr' (OpenEXR half RGBA), 'ktx2' (RGBA16F cube
   * + prefiltered chain). Work in flight finishes first, so radiance and levels are of one build.
   */
  exportProbe(probe: number, format: ExportFormat): Promise<Uint8Array> {
    this.finishPendingWork();
    return encodeProbe(this.readProbe(probe), format);
  }

  /** Every lit probe, every format and a sidecar each, in one zip (work in flight finished first). */
  exportSession(name = this.current?.source.label ?? 'session'): Promise<Uint8Array> {
    this.finishPendingWork();
    return sessionZip(name, this.litProbes().map((p) => this.readProbe(p)));
  }

  /**
   * A probe's lighting on a row of material spheres, drawn by lumicap's own shading
   * (render/probePreview.ts: the camera and layout), at an exposure (default: the last
   * frame's, so the spheres look as the camera would show them). RGBA8, rows bottom-up.
   */
  async previewProbe(probe: number, materials: readonly PreviewMaterial[], { size = 128, exposure }: { size?: number; exposure?: number } = {}): Promise<{ width: number; height: number; rgba: Uint8Array }> {
    const c = this.current;
    const lighting = c?.pipeline.lightingOf(probe);
    if (!c || !lighting) throw new Error(`probe ${probe} has no lighting yet`);
    const key = JSON.stringify([materials, size]);
    if (this.preview?.key !== key) {
      this.preview?.preview.dispose();
      this.preview = null;
      this.options.sharedContext?.();
      try {
        this.preview = { key, preview: await ProbePreview.create(this.gpu, materials, size) };
      } finally {
        this.options.sharedContext?.();
      }
    }
    const preview = this.preview.preview;
    const e = exposure ?? c.pipeline.capture.frameExposureSeconds;
    const rgba = this.gpuWork(() => preview.render(lighting, this.ibl.brdfLut, e));
    return { width: preview.width, height: size, rgba };
  }

  /** Stops playback and frees the capture's GPU memory. */
  stop(): void {
    if (!this.current) return;
    this.current.player?.pause();
    const pipeline = this.current.pipeline;
    this.gpuWork(() => pipeline.dispose());
    this.current = null;
  }

  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.stop();
    this.gpuWork(() => {
      this.preview?.preview.dispose();
      this.ibl.dispose();
      this.gpu.dispose();
    });
  }
}
