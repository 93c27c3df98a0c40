// Plays a glTF model's first animation in a loop at wall-clock time, with pause and play
// (the page's Object section): the pose for the frame about to be drawn. Posing itself is
// render/gltfAnimation.ts; this only keeps the clock.
import type { GltfSceneData } from '../core/lumicap_core';
import { GltfAnimator, type GltfPose } from '../render/gltfAnimation';

export class AnimationPlayer {
  private readonly animator: GltfAnimator;
  readonly clip = 0;
  private startMs: number | null = null;
  /** Seconds into the clip when paused (null: playing). */
  private pausedAt: number | null = null;

  constructor(scene: GltfSceneData) {
    this.animator = new GltfAnimator(scene);
  }

  /** Null for a model without animations (nothing to play). */
  static forModel(scene: GltfSceneData): AnimationPlayer | null {
    return scene.animations.some((a) => a.channels.length > 0 && a.durationSeconds > 0) ? new AnimationPlayer(scene) : null;
  }

  get clipName(): string {
    return this.animator.clips[this.clip]!.name;
  }

  get playing(): boolean {
    return this.pausedAt === null;
  }

  /** Seconds into the clip at `nowMs` (looping). */
  seconds(nowMs: number): number {
    if (this.pausedAt !== null) return this.pausedAt;
    this.startMs ??= nowMs;
    const duration = this.animator.clips[this.clip]!.durationSeconds;
    return ((nowMs - this.startMs) / 1000) % duration;
  }

  setPlaying(on: boolean, nowMs: number): void {
    if (on === this.playing) return;
    if (on) {
      this.startMs = nowMs - this.pausedAt! * 1000;
      this.pausedAt = null;
    } else {
      this.pausedAt = this.seconds(nowMs);
    }
  }

  poseAt(nowMs: number): GltfPose {
    return this.animator.pose(this.clip, this.seconds(nowMs));
  }
}
