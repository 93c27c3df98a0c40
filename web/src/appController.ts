// The app's data flow: source -> core decision -> (GPU capture, IBL: later issues) ->
// rendering. Owns the WebGL2 context's passes, the core scheduler and the player.
import { CoreScheduler, type SchedulerFrame } from './core/captureScheduler';
import type { LumicapCoreModule } from './core/lumicap_core';
import { CameraBackdropPass } from './render/cameraBackdrop';
import type { Frame } from './sources/frame';
import type { FrameSource } from './sources/frameSource';
import { type PlaybackSpeed, SessionPlayer } from './sources/sessionPlayer';

export interface AppView {
  frame(frame: Frame, count: number): void;
  capture(scheduler: CoreScheduler, decision: ReturnType<CoreScheduler['onFrame']>): void;
  source(source: FrameSource, player: SessionPlayer): void;
  playing(isPlaying: boolean, ended: boolean): void;
  error(message: string): void;
}

export class AppController {
  private readonly backdrop: CameraBackdropPass;
  private player: SessionPlayer | null = null;
  private scheduler: CoreScheduler | null = null;
  private readonly schedulerFrame: SchedulerFrame = {
    timestampSeconds: 0, imageId: 0, position: [0, 0, 0], orientation: [0, 0, 0, 1],
    intrinsics: { fx: 1, fy: 1, cx: 0, cy: 0, width: 1, height: 1 }, exposure: { seconds: 0, iso: 0, source: 'unknown' }, canSetExposure: false,
  };
  framesShown = 0;

  constructor(
    readonly gl: WebGL2RenderingContext,
    private readonly core: LumicapCoreModule,
    private readonly view: AppView,
  ) {
    this.backdrop = new CameraBackdropPass(gl);
  }

  get currentPlayer(): SessionPlayer | null {
    return this.player;
  }

  /** Switches to a new source; the previous one is stopped and released. */
  open(source: FrameSource, { autoplay = true, speed = 1 as PlaybackSpeed } = {}): void {
    this.player?.pause();
    this.player?.source.dispose();
    this.scheduler?.dispose();
    this.scheduler = new CoreScheduler(this.core);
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
    this.backdrop.upload(frame.image);
    this.backdrop.draw();
    const s = this.schedulerFrame;
    s.timestampSeconds = frame.timestampSeconds;
    s.imageId = frame.index;
    s.position = frame.worldFromCamera.position;
    s.orientation = frame.worldFromCamera.orientation;
    s.intrinsics = frame.intrinsics;
    s.exposure = frame.exposure;
    s.canSetExposure = source.capabilities.canSetExposure;
    const decision = this.scheduler!.onFrame(s);
    this.framesShown++;
    this.view.frame(frame, source.frameCount);
    this.view.capture(this.scheduler!, decision);
  }
}
