// The app's clock: seconds of session time shown so far (the sum of the forward steps of
// the shown frames' timestamps; seeking back or looping adds nothing). It times what the
// user sees change over time (the cross-fade to a new probe's light), so playback at any
// speed, seeking and tests are repeatable: nothing depends on the wall clock.
export class FrameClock {
  private last: number | null = null;
  private elapsed = 0;

  /** Advances to a frame's timestamp (seconds); returns the clock. */
  advance(timestampSeconds: number): number {
    if (this.last !== null && timestampSeconds > this.last) this.elapsed += timestampSeconds - this.last;
    this.last = timestampSeconds;
    return this.elapsed;
  }

  get seconds(): number {
    return this.elapsed;
  }

  reset(): void {
    this.last = null;
    this.elapsed = 0;
  }
}
