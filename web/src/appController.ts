// The app's data flow: source -> core decision -> GPU capture -> (IBL: a later issue) ->
// rendering. Owns the canvas passes, the capture engine and the player.
import type { FrameDecision } from './core/captureScheduler';
import type { LumicapCoreModule } from './core/lumicap_core';
import { CaptureEngine, type CaptureOptions } from './capture/captureEngine';
import { CameraBackdropPass } from './render/cameraBackdrop';
import { CubePreviewPass } from './render/cubePreview';
import type { Frame } from './sources/frame';
import type { FrameSource } from './sources/frameSource';
import { type PlaybackSpeed, SessionPlayer } from './sources/sessionPlayer';

export interface AppView {
  frame(frame: Frame, count: number): void;
  capture(engine: CaptureEngine, decision: FrameDecision): void;
  source(source: FrameSource, player: SessionPlayer): void;
  playing(isPlaying: boolean, ended: boolean): void;
  error(message: string): void;
}

export class AppController {
  private readonly backdrop: CameraBackdropPass;
  private readonly preview: CubePreviewPass;
  private player: SessionPlayer | null = null;
  private engine: CaptureEngine | null = null;
  private previewExposure = new Map<number, number>();
  framesShown = 0;
  showPreview = true;

  constructor(
    readonly gl: WebGL2RenderingContext,
    private readonly core: LumicapCoreModule,
    private readonly view: AppView,
    public captureOptions: Partial<CaptureOptions> = {},
  ) {
    this.backdrop = new CameraBackdropPass(gl);
    this.preview = new CubePreviewPass(gl);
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
    this.previewExposure.clear();
    this.framesShown = 0;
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

  private onFrame(frame: Frame, source: FrameSource): void {
    const engine = this.engine!;
    const buildsBefore = engine.completedBuilds.length;
    const decision = engine.onFrame(frame, source.capabilities);
    if (engine.completedBuilds.length > buildsBefore) {
      // Tone-map the debug view around the new map's ambient level (18% grey).
      const a = engine.lastAmbient();
      const lum = 0.2126 * a[0] + 0.7152 * a[1] + 0.0722 * a[2];
      this.previewExposure.set(engine.completedBuilds[engine.completedBuilds.length - 1]!.probe, lum > 0 ? 0.18 / lum : 1);
    }
    this.backdrop.upload(frame.image);
    this.backdrop.draw();
    this.drawPreview(decision.probe);
    this.framesShown++;
    this.view.frame(frame, source.frameCount);
    this.view.capture(engine, decision);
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
