// The images' orientation offsets about one world axis as one linear-Gaussian estimate
// (issue #16): a Kalman filter over a static state, so its estimate is the batch
// least-squares one (a smoother: later registrations correct earlier times too). The
// state holds a jitter J_k for every image a build placed or a registration measured
// (prior N(0, jitterSigma^2), independent) and, on the axis that drifts (yaw), the drift
// theta at knots every KNOT_SECONDS from the session's start, linear between them:
// theta(t_0) = 0 (initialOffsetSigma), the first step the prior rate, then each knot
// continues the line through the two before it within the rate's random walk (the
// second difference of an integrated random walk: variance 2/3 q dt^3). A registration
// of image j aligned with the build's images k (shares w_k, placed with offsets u_k)
// measured
//   y_j = z_j - sum_k w_k u_k = theta(t_j) + J_j - sum_k w_k (theta(t_k) + J_k) + noise,
// linear in the state, its noise the registration's own error only. Unlike taking each
// registration's noise as independent (driftEstimator.ts's 'independent' model), this
// knows that registrations aligned with the same images share those images' jitter,
// and unlike a filter on (theta, rate) at the latest time (which forgets theta(0) = 0 as
// its prediction noise grows, 0.27 degrees over a minute at the default random walk, and
// extrapolates the latest rate back to old images) it keeps every time's drift a state.
// A one-dimensional pose graph solved incrementally; the state is bounded by
// marginalizing the oldest images and knots (their estimate kept as a constant with its
// variance).
import type { DriftFilterParameters } from './driftFilter';

/** Images whose jitter is a state at once (P is n^2 doubles, n <= 348: 0.97 MB). */
export const MAX_IMAGE_STATES = 300;
/** The drift's knot spacing (seconds): the rate's random walk (0.001 deg/s/sqrt(s)) bends the line by 0.003 degrees over it, the registrations' spans are 1-30 s. */
export const KNOT_SECONDS = 5;
/** Drift knots that are states at once (4 minutes); older ones are marginalized. */
export const MAX_KNOT_STATES = 48;
/** Marginalized images or knots whose estimate is kept (later registrations may be aligned with them), oldest dropped first. */
const MAX_FROZEN = 8192;

interface Frozen {
  value: number;
  variance: number;
}

export interface AlignedTerm {
  imageId: number;
  timestampSeconds: number;
  share: number;
}

export class OffsetGraph {
  /** State: the drift knots and the images' jitters, in the order they were added (index maps below). */
  private x: number[] = [];
  private p: number[][] = [];
  /** theta's knot 0 time (seconds on the frames' clock); null until startAt or the first measurement (then the earliest time it involves). */
  private start: number | null = null;
  /** Knot number -> state index (knot m at start + m KNOT_SECONDS), oldest first. */
  private readonly knots = new Map<number, number>();
  private readonly frozenKnots = new Map<number, Frozen>();
  private nextKnot = 0;
  /** Image id -> state index, oldest first. */
  private readonly index = new Map<number, number>();
  private readonly frozen = new Map<number, Frozen>();

  constructor(
    readonly parameters: DriftFilterParameters,
    /** true: the axis drifts (yaw): theta at the knots is a state. */
    readonly drifts: boolean,
  ) {}

  /** The session's first frame time: theta = 0 then. Later calls change nothing. */
  startAt(t: number): void {
    if (this.start === null && Number.isFinite(t)) this.start = t;
  }

  /** The estimated drift at time t (radians; 0 on an axis that does not drift): between knots linear, after the last one along its line. */
  driftAt(t: number): number {
    if (!this.drifts || this.nextKnot === 0 || !Number.isFinite(t)) return 0;
    const u = (t - this.start!) / KNOT_SECONDS;
    const last = this.nextKnot - 1; // at least 1: knots are added two at a time at first (ensureKnotsTo)
    if (u >= last) {
      const end = this.knotValue(last);
      return end + (u - last) * (end - this.knotValue(last - 1));
    }
    let value = 0;
    for (const [m, c] of this.interpolation(t)) value += c * this.knotValue(m);
    return value;
  }

  /** The estimated drift rate at the latest knots (radians / s). */
  get rate(): number {
    if (!this.drifts || this.nextKnot < 2) return 0;
    return (this.knotValue(this.nextKnot - 1) - this.knotValue(this.nextKnot - 2)) / KNOT_SECONDS;
  }

  /** Images whose jitter is a state now (at most MAX_IMAGE_STATES). */
  get imageStates(): number {
    return this.index.size;
  }

  /** Drift knots that are states now (at most MAX_KNOT_STATES). */
  get knotStates(): number {
    return this.knots.size;
  }

  /** An image's estimated jitter (radians; 0 when it has none). */
  jitterOf(imageId: number): number {
    const k = this.index.get(imageId);
    if (k !== undefined) return this.x[k]!;
    return this.frozen.get(imageId)?.value ?? 0;
  }

  /**
   * Makes an image's jitter a state: new (prior N(0, jitterSigma^2)), or back from its
   * marginal when it was marginalized (its correlation with the rest is lost, but the
   * registrations aligned with it from now on share its error again rather than each
   * taking it as noise of its own). The least recently measured image gives its state up.
   */
  ensure(imageId: number): void {
    const k = this.index.get(imageId);
    if (k !== undefined) {
      this.index.delete(imageId); // a Map keeps insertion order: re-inserted, it is the most recent
      this.index.set(imageId, k);
      return;
    }
    if (this.index.size >= MAX_IMAGE_STATES) this.marginalize(this.index, this.frozen);
    const f = this.frozen.get(imageId);
    this.frozen.delete(imageId);
    this.index.set(imageId, this.addState([], f?.value ?? 0, f?.variance ?? this.parameters.jitterSigma ** 2));
  }

  /**
   * A registration of image j (at t) aligned with `aligned` measured y on this axis.
   * Returns false when the gate refused it (nothing changes then but new priors).
   */
  measure(imageId: number, t: number, y: number, aligned: readonly AlignedTerm[], eccVariance: number | null = null): boolean {
    if (![t, y].every(Number.isFinite) || !aligned.every((a) => Number.isFinite(a.timestampSeconds) && Number.isFinite(a.share))) return false;
    if (aligned.length >= MAX_IMAGE_STATES) return false; // every image involved must be a state at once
    for (const a of aligned) this.ensure(a.imageId);
    this.ensure(imageId);
    // Knots through the latest time involved (a retry's map images can be later than it).
    // Without startAt the earliest time is the start: a clock's absolute time would
    // otherwise ask for a knot every 5 s since its epoch.
    if (this.drifts) {
      this.start ??= aligned.reduce((earliest, a) => Math.min(earliest, a.timestampSeconds), t);
      this.ensureKnotsTo(aligned.reduce((latest, a) => Math.max(latest, a.timestampSeconds), t));
    }
    // H as (index, coefficient) pairs. Every image involved is a state now (ensure);
    // marginalized knots are constants: they move to y, their variance to r.
    const h = new Map<number, number>();
    let r = Math.max(this.parameters.registrationSigma ** 2, eccVariance !== null && Number.isFinite(eccVariance) ? this.parameters.eccVarianceGain * eccVariance : 0);
    const add = (state: number, c: number) => h.set(state, (h.get(state) ?? 0) + c);
    const addDrift = (time: number, c: number) => {
      if (!this.drifts) return;
      for (const [m, w] of this.interpolation(time)) {
        const k = this.knots.get(m);
        if (k !== undefined) add(k, c * w);
        else {
          const f = this.frozenKnots.get(m) ?? { value: 0, variance: 0 };
          y -= c * w * f.value;
          r += (c * w) ** 2 * f.variance;
        }
      }
    };
    for (const a of aligned) {
      add(this.index.get(a.imageId)!, -a.share);
      addDrift(a.timestampSeconds, -a.share);
    }
    add(this.index.get(imageId)!, 1);
    addDrift(t, 1);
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

  /** theta(t) as knot coefficients: linear between the two knots around t (knot 0 before the start). */
  private interpolation(t: number): Array<[number, number]> {
    const u = Math.max(0, (t - (this.start ?? 0)) / KNOT_SECONDS);
    const m = Math.floor(u);
    const a = u - m;
    return a === 0 ? [[m, 1]] : [
      [m, 1 - a],
      [m + 1, a],
    ];
  }

  private knotValue(m: number): number {
    const k = this.knots.get(m);
    return k !== undefined ? this.x[k]! : (this.frozenKnots.get(m)?.value ?? 0);
  }

  /** Adds knots up to the first at or after t, each with its prior given the ones before. */
  private ensureKnotsTo(t: number): void {
    if (this.start === null) return;
    const needed = Math.floor(Math.max(0, (t - this.start) / KNOT_SECONDS)) + 1;
    const { initialOffsetSigma, initialRateSigma, rateRandomWalk } = this.parameters;
    const q = rateRandomWalk ** 2;
    const dt = KNOT_SECONDS;
    while (this.nextKnot <= needed) {
      const m = this.nextKnot++;
      if (this.knots.size >= MAX_KNOT_STATES) this.marginalize(this.knots, this.frozenKnots);
      let state: number;
      if (m === 0) state = this.addState([], 0, initialOffsetSigma ** 2);
      else if (m === 1) state = this.addState([[this.knots.get(0), 1]], 0, (initialRateSigma * dt) ** 2 + (q * dt ** 3) / 3);
      else {
        // theta_m = 2 theta_(m-1) - theta_(m-2) + w: the line through the last two, bent by
        // the rate's random walk. (Consecutive second differences of an integrated random
        // walk correlate by 1/4, taken as independent here: the rate's random walk is in
        // effect 0.82 of rateRandomWalk.) Both are states: only the oldest of
        // MAX_KNOT_STATES is ever marginalized.
        state = this.addState([[this.knots.get(m - 1), 2], [this.knots.get(m - 2), -1]], 0, (2 / 3) * q * dt ** 3);
      }
      this.knots.set(m, state);
    }
  }

  /** A new state x = sum c_i x_i + constant + w (w ~ N(0, variance), independent): returns its index. */
  private addState(from: ReadonlyArray<readonly [number | undefined, number]>, constant: number, variance: number): number {
    const n = this.x.length;
    const terms = from.filter((f): f is [number, number] => f[0] !== undefined);
    let value = constant;
    const cross = new Array<number>(n).fill(0); // cov(new, x_j) = sum c_i P_ij
    for (const [i, c] of terms) {
      value += c * this.x[i]!;
      for (let j = 0; j < n; j++) cross[j]! += c * this.p[i]![j]!;
    }
    let own = variance;
    for (const [i, c] of terms) own += c * cross[i]!;
    this.x.push(value);
    for (let j = 0; j < n; j++) this.p[j]!.push(cross[j]!);
    this.p.push([...cross, own]);
    return n;
  }

  /** Drops the oldest state of a kind: its estimate and variance become constants (a Gaussian's marginal: exact for what stays). */
  private marginalize(kind: Map<number, number>, frozen: Map<number, Frozen>): void {
    const [key, k] = kind.entries().next().value as [number, number];
    frozen.set(key, { value: this.x[k]!, variance: this.p[k]![k]! });
    if (frozen.size > MAX_FROZEN) frozen.delete(frozen.keys().next().value as number);
    kind.delete(key);
    this.x.splice(k, 1);
    this.p.splice(k, 1);
    for (const row of this.p) row.splice(k, 1);
    for (const map of [this.index, this.knots]) for (const [id, i] of map) if (i > k) map.set(id, i - 1);
  }
}
