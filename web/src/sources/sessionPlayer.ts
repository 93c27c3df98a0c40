// The clock over a FrameSource: plays at recorded speed or as fast as the consumer
// takes frames ('max', for eval and bench), pauses, seeks, loops. Frames are
// delivered in order, one at a time: the next is requested only when the consumer's
// callback has finished, so a slow pipeline slows playback instead of piling up.
// Looping starts again at frame 0 with the source's own timestamps (they restart): the
// consumer tells a loop from the `looped` event or `loops` (the app shows the frames
// again and captures none of them twice, appController.ts).
import type { Frame } from './frame';
import { releaseFrame } from './frame';
import type { FrameSource } from './frameSource';

export type PlaybackSpeed = number | 'max';

export interface PlayerEvents {
  frame(frame: Frame): void | Promise<void>;
  ended?(): void;
  /** Playback wrapped around to frame 0 (loop on); `loops` counts the wraps. */
  looped?(loops: number): void;
  error?(error: Error): void;
}

export class SessionPlayer {
  private nextIndex = 0;
  private playing = false;
  private runId = 0;
  private wraps = 0;
  speed: PlaybackSpeed = 1;
  loop = false;

  constructor(
    readonly source: FrameSource,
    private readonly events: PlayerEvents,
    private readonly now: () => number = () => performance.now() / 1000,
  ) {}

  get isPlaying(): boolean {
    return this.playing;
  }
  /** How many times playback wrapped around to frame 0 (loop on). */
  get loops(): number {
    return this.wraps;
  }
  /** Index of the frame that will be delivered next. */
  get position(): number {
    return this.nextIndex;
  }

  play(): void {
    if (this.playing) return;
    if (this.nextIndex >= this.source.frameCount) this.nextIndex = 0;
    this.playing = true;
    void this.run(++this.runId);
  }

  pause(): void {
    this.playing = false;
    this.runId++;
  }

  /** Moves to frame index; when paused, delivers that frame once so it is shown. */
  async seek(index: number): Promise<void> {
    const i = Math.min(Math.max(Math.round(index), 0), Math.max(this.source.frameCount - 1, 0));
    const wasPlaying = this.playing;
    this.pause();
    this.nextIndex = i;
    if (wasPlaying) this.play();
    else await this.deliver(i);
  }

  private async deliver(i: number): Promise<boolean> {
    let frame: Frame;
    try {
      frame = await this.source.frame(i);
    } catch (e) {
      this.playing = false;
      this.events.error?.(e as Error);
      return false;
    }
    try {
      await this.events.frame(frame);
    } finally {
      releaseFrame(frame);
    }
    return true;
  }

  private async run(id: number): Promise<void> {
    const count = this.source.frameCount;
    const startIndex = this.nextIndex;
    const startWall = this.now();
    const startMedia = this.source.timestampOf(startIndex);
    while (this.playing && id === this.runId) {
      if (this.nextIndex >= count) {
        if (this.loop && count > 0) {
          this.nextIndex = 0;
          this.wraps++;
          this.events.looped?.(this.wraps);
          void this.run(++this.runId);
          return;
        }
        this.playing = false;
        this.events.ended?.();
        return;
      }
      const i = this.nextIndex;
      if (this.speed !== 'max') {
        const due = (this.source.timestampOf(i) - startMedia) / this.speed - (this.now() - startWall);
        if (due > 0) await new Promise((r) => setTimeout(r, due * 1000));
        if (!this.playing || id !== this.runId) return;
      }
      const ok = await this.deliver(i);
      if (!ok || id !== this.runId) return;
      this.nextIndex = i + 1;
      if (this.speed === 'max') await new Promise((r) => setTimeout(r, 0)); // let the page breathe
    }
  }
}
