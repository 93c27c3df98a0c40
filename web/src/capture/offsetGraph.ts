// The images' orientation offsets about one world axis as one linear-Gaussian estimate
// (issue #16): a Kalman filter whose state holds, besides the drift theta and its rate
// (yaw only), a jitter J_k for every image a build placed or a registration measured
// (prior N(0, jitterSigma^2), independent). A registration of image j aligned with the
// build's images k (shares w_k, placed with offsets u_k) measured
//   y_j = z_j - sum_k w_k u_k = theta(t_j) + J_j - sum_k w_k (theta(t_k) + J_k) + noise,
// with theta(tau) = theta - rate (t - tau) at the filter's time t: linear in the state,
// its noise the registration's own error only. Unlike taking each registration's noise
// as independent (driftEstimator.ts's 'independent' model), this knows that registrations
// aligned with the same images share those images' jitter: the images never registered
// themselves (a session's first maps) no longer bias the rate, and their own jitter is
// estimated from the registrations aligned with them. A one-dimensional pose graph
// solved incrementally; the state is bounded by marginalizing the oldest images (their
// estimate is kept as a constant with its variance).
import type { DriftFilterParameters } from './driftFilter';

/** Images whose jitter is a state at once (P is (n + 2)^2 doubles: 0.7 MB at 300). */
export const MAX_IMAGE_STATES = 300;
/** Marginalized images whose estimate is kept (later registrations may be aligned with them), oldest dropped first. */
const MAX_FROZEN = 8192;

export interface AlignedTerm {
  imageId: number;
  timestampSeconds: number;
  share: number;
}

export class OffsetGraph {
  /** State: [theta, rate] (with drift), then one jitter per image in `index`. */
  private x: number[];
  private p: number[][];
  private time: number | null = null;
  private readonly index = new Map<number, number>();
  private readonly frozen = new Map<number, { value: number; variance: number }>();
  private readonly base: number;

  constructor(
    readonly parameters: DriftFilterParameters,
    /** true: the axis drifts (yaw): theta and its rate are states. */
    readonly drifts: boolean,
  ) {
    this.base = drifts ? 2 : 0;
    this.x = drifts ? [0, 0] : [];
    this.p = drifts
      ? [
          [parameters.initialOffsetSigma ** 2, 0],
          [0, parameters.initialRateSigma ** 2],
        ]
      : [];
  }

  startAt(t: number): void {
    if (this.time === null && Number.isFinite(t)) this.time = t;
  }

  /** The filtered drift at time t (radians; 0 on an axis that does not drift). */
  driftAt(t: number): number {
    if (!this.drifts) return 0;
    const dt = this.time === null ? 0 : t - this.time;
    return this.x[0]! + this.x[1]! * dt;
  }

  get rate(): number {
    return this.drifts ? this.x[1]! : 0;
  }

  /** Images whose jitter is a state now (at most MAX_IMAGE_STATES). */
  get imageStates(): number {
    return this.index.size;
  }

  /** An image's estimated jitter (radians; 0 when it has none). */
  jitterOf(imageId: number): number {
    const k = this.index.get(imageId);
    if (k !== undefined) return this.x[k]!;
    return this.frozen.get(imageId)?.value ?? 0;
  }

  /** Makes an image's jitter a state (prior N(0, jitterSigma^2)) unless it is one or was marginalized. */
  ensure(imageId: number): void {
    if (this.index.has(imageId) || this.frozen.has(imageId)) return;
    if (this.index.size >= MAX_IMAGE_STATES) this.marginalizeOldest();
    const n = this.x.length;
    this.x.push(0);
    for (const row of this.p) row.push(0);
    const row = new Array<number>(n + 1).fill(0);
    row[n] = this.parameters.jitterSigma ** 2;
    this.p.push(row);
    this.index.set(imageId, n);
  }

  /**
   * A registration of image j (at t) aligned with `aligned` measured y on this axis.
   * Returns false when the gate refused it (nothing changes then).
   */
  measure(imageId: number, t: number, y: number, aligned: readonly AlignedTerm[]): boolean {
    if (![t, y].every(Number.isFinite)) return false;
    for (const a of aligned) this.ensure(a.imageId);
    this.ensure(imageId);
    this.advanceTo(t);
    const now = this.time ?? t;
    // H as (index, coefficient) pairs; constants (marginalized images) move to y.
    const h = new Map<number, number>();
    const add = (i: number, c: number) => h.set(i, (h.get(i) ?? 0) + c);
    let r = this.parameters.registrationSigma ** 2;
    let total = 0;
    let weightedDt = 0;
    for (const a of aligned) {
      total += a.share;
      weightedDt += a.share * (a.timestampSeconds - now);
      const k = this.index.get(a.imageId);
      if (k !== undefined) add(k, -a.share);
      else {
        const f = this.frozen.get(a.imageId) ?? { value: 0, variance: this.parameters.jitterSigma ** 2 };
        y += a.share * f.value;
        r += a.share * a.share * f.variance;
      }
    }
    if (this.drifts) {
      add(0, 1 - total);
      add(1, t - now - weightedDt);
    }
    add(this.index.get(imageId)!, 1);
    const terms = [...h].filter(([, c]) => c !== 0);
    const n = this.x.length;
    const ph = new Array<number>(n).fill(0); // P H^T
    for (const [i, c] of terms) for (let row = 0; row < n; row++) ph[row]! += c * this.p[row]![i]!;
    let s = r;
    let predicted = 0;
    for (const [i, c] of terms) {
      s += c * ph[i]!;
      predicted += c * this.x[i]!;
    }
    const innovation = y - predicted;
    if (innovation * innovation > this.parameters.gateSigmas ** 2 * s) return false;
    // Huber: beyond huberSigmas of its innovation a measurement counts as one at that
    // distance (its variance inflated so that the update is capped there): a false match
    // the gate let through moves the estimate by at most that much.
    const c2 = this.parameters.huberSigmas ** 2 * s;
    if (innovation * innovation > c2) s *= Math.sqrt((innovation * innovation) / c2);
    for (let i = 0; i < n; i++) this.x[i]! += (ph[i]! / s) * innovation;
    for (let i = 0; i < n; i++) {
      const gi = ph[i]! / s;
      const row = this.p[i]!;
      for (let j = 0; j < n; j++) row[j]! -= gi * ph[j]!;
    }
    return true;
  }

  /** F = [[1, dt], [0, 1]] on (theta, rate), identity on the jitters; Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]]. */
  private advanceTo(t: number): void {
    if (!this.drifts) {
      this.time = this.time === null ? t : Math.max(this.time, t);
      return;
    }
    if (this.time !== null && t <= this.time) return;
    const dt = this.time === null ? t : t - this.time;
    const q = this.parameters.rateRandomWalk ** 2;
    const p = this.p;
    const n = this.x.length;
    this.x[0]! += dt * this.x[1]!;
    for (let j = 0; j < n; j++) p[0]![j]! += dt * p[1]![j]!;
    for (let i = 0; i < n; i++) p[i]![0]! += dt * p[i]![1]!;
    p[0]![0]! += (q * dt ** 3) / 3;
    p[0]![1]! += (q * dt * dt) / 2;
    p[1]![0]! += (q * dt * dt) / 2;
    p[1]![1]! += q * dt;
    this.time = t;
  }

  /** Drops the oldest image's state: its estimate and variance become constants (a Gaussian's marginal: exact for what stays). */
  private marginalizeOldest(): void {
    const [imageId, k] = this.index.entries().next().value as [number, number];
    this.frozen.set(imageId, { value: this.x[k]!, variance: this.p[k]![k]! });
    if (this.frozen.size > MAX_FROZEN) this.frozen.delete(this.frozen.keys().next().value as number);
    this.index.delete(imageId);
    this.x.splice(k, 1);
    this.p.splice(k, 1);
    for (const row of this.p) row.splice(k, 1);
    for (const [id, i] of this.index) if (i > k) this.index.set(id, i - 1);
  }
}
