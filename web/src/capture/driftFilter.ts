// The tracker's orientation error as a slowly varying world-frame rotation (issue #16;
// the thesis's main error source, 5.1 and 5.4: visual-inertial odometry drifts mostly in
// yaw, slowly). Yaw about gravity is the one rotation visual-inertial odometry cannot
// observe (Hesch et al. 2014, "Consistency analysis and improvement of vision-aided
// inertial navigation": its unobservable directions are global position and yaw), while
// gravity holds pitch and roll; WebXR's reference spaces have +Y up. So the drift is a
// yaw angle theta(t) about world +Y (trueOrientation ~ R_y(theta) * reported), zero when
// the session starts (the tracker's frame is the world's then), filtered by a Kalman
// filter on (theta, its rate): the rate follows a random walk, so a steady drift is
// tracked without lag and a changing one within seconds. (Filtering all three axes let
// pitch and roll wander by up to 0.7 degrees in the eval, where they do not drift.)
//
// The measurements are registrations of kept images to a probe's map (rotation_registration.h).
// A map is only as right as the images it was built from: it is rotated by their mean
// error b, the same for every image registered to it. So each map version (each build)
// has a bias state b_v, and a registration to version v measures z = theta(t) - b_v +
// noise. The bias cancels between registrations to one map, which fixes the rate, and the
// rate with theta(0) = 0 fixes theta: without b_v, the first map's error (the drift and
// jitter of its first images, 0.25-0.3 degrees in the eval) passed to every later image.
import { quatFromAxisAngle } from '../common/quat';
import type { Quat } from '../common/vec';

const DEG = Math.PI / 180;

export interface DriftFilterParameters {
  /** One registration's noise as a measurement of theta - b: the tracker's per-frame jitter plus the registration's own error (radians). */
  measurementSigma: number;
  /** The drift rate's random walk: its standard deviation grows by this per sqrt(second) (radians / s / sqrt(s)). */
  rateRandomWalk: number;
  /** The rate's prior standard deviation (radians / s): 10 degrees per minute is a poor tracker. */
  initialRateSigma: number;
  /** theta's prior standard deviation at the session's start (radians). */
  initialOffsetSigma: number;
  /** A measurement further than this many standard deviations of its innovation is refused (a false match). */
  gateSigmas: number;
  /** Map versions whose biases are still estimated; older ones keep their last estimate (bounded state). */
  maxMapVersions: number;
}

export const DEFAULT_DRIFT_FILTER: DriftFilterParameters = {
  measurementSigma: 0.2 * DEG,
  rateRandomWalk: 0.001 * DEG,
  initialRateSigma: 0.2 * DEG,
  initialOffsetSigma: 0.02 * DEG,
  gateSigmas: 4,
  maxMapVersions: 16,
};

/** One axis: x = [theta, rate, b_1 .. b_k], covariance P (row-major, (k + 2)^2). */
class AxisKalman {
  x: number[];
  p: number[][];

  constructor(offsetSigma: number, rateSigma: number) {
    this.x = [0, 0];
    this.p = [
      [offsetSigma ** 2, 0],
      [0, rateSigma ** 2],
    ];
  }

  /** F = [[1, dt], [0, 1]] on (theta, rate), identity on the biases; Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]]. */
  predict(dt: number, q: number): void {
    if (dt <= 0) return;
    const n = this.x.length;
    this.x[0]! += dt * this.x[1]!;
    const p = this.p;
    for (let j = 0; j < n; j++) p[0]![j]! += dt * p[1]![j]!;
    for (let i = 0; i < n; i++) p[i]![0]! += dt * p[i]![1]!;
    p[0]![0]! += (q * dt ** 3) / 3;
    p[0]![1]! += (q * dt * dt) / 2;
    p[1]![0]! += (q * dt * dt) / 2;
    p[1]![1]! += q * dt;
  }

  /** z = theta - b_k (k: a bias index >= 2) or theta (k < 0); returns the innovation and its variance. */
  innovation(z: number, k: number, r: number): { y: number; s: number } {
    const h = (v: number[]) => v[0]! - (k >= 0 ? v[k]! : 0);
    const hp = this.p.map((row) => h(row)); // (P H^T)
    return { y: z - h(this.x), s: h(hp) + r };
  }

  update(z: number, k: number, r: number): void {
    const { y, s } = this.innovation(z, k, r);
    const ph = this.p.map((row) => row[0]! - (k >= 0 ? row[k]! : 0));
    const gain = ph.map((v) => v / s);
    const n = this.x.length;
    for (let i = 0; i < n; i++) this.x[i]! += gain[i]! * y;
    for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) this.p[i]![j]! -= gain[i]! * ph[j]!;
  }

  /**
   * A new state a . x - a . mean(x) + noise: zero mean, with the covariance and
   * correlations the combination has (a: coefficient per state index), plus `variance`.
   */
  addCombination(a: ReadonlyMap<number, number>, variance: number): number {
    const n = this.x.length;
    const cross = this.p.map((row) => [...a].reduce((sum, [k, c]) => sum + c * row[k]!, 0)); // P a
    const self = [...a].reduce((sum, [k, c]) => sum + c * cross[k]!, 0) + variance; // a^T P a + variance
    this.x.push(0);
    this.p.forEach((row, i) => row.push(cross[i]!));
    this.p.push([...cross, self]);
    return n;
  }

  removeBias(k: number): number {
    const value = this.x[k]!;
    this.x.splice(k, 1);
    this.p.splice(k, 1);
    for (const row of this.p) row.splice(k, 1);
    return value;
  }
}

export class DriftFilter {
  /** The yaw axis's filter (one AxisKalman: pitch and roll do not drift). */
  private readonly axes: AxisKalman[];
  private time: number | null = null;
  /** Map version -> its bias's index in the state (live), or its frozen estimate. */
  private readonly live = new Map<number, number>();
  private readonly frozen = new Map<number, [number, number, number]>();
  private nextVersion = 1;

  constructor(readonly parameters: DriftFilterParameters = DEFAULT_DRIFT_FILTER) {
    this.axes = [new AxisKalman(parameters.initialOffsetSigma, parameters.initialRateSigma)];
  }

  /** The filtered drift at time t as a rotation vector (radians, world axes: yaw only), extrapolated along the rate. */
  offsetAt(t: number): [number, number, number] {
    const dt = this.time === null ? 0 : t - this.time;
    const a = this.axes[0]!;
    return [0, a.x[0]! + a.x[1]! * dt, 0];
  }

  /** C(t): the world-frame correction, trueOrientation ~ C(t) * reported. */
  correctionAt(t: number): Quat {
    return rotationVectorToQuat(this.offsetAt(t));
  }

  /**
   * A probe's map was built at time t: a new map version. Its bias is minus the mean
   * error of the images it was built from: an image at time t_i the filter corrects errs
   * by theta^(t_i) - theta(t_i) = (theta^ - theta) - (rate^ - rate)(t - t_i) plus its
   * jitter, one registered to version v by (b^_v - b_v) (it took b^_v for b_v). So
   * b_new = sum_v w_v (b_v - b^_v) + w_f [(theta - theta^) - (rate - rate^)(t - mean t_i)]
   * + jitter (w: the images' shares): a combination of the states, with their
   * correlations, which keeps a rebuilt map tied to the one before it.
   */
  newMapVersion(t: number, registered: ReadonlyMap<number, number>, filtered: number, filteredMeanTime = t): number {
    this.advanceTo(t);
    const id = this.nextVersion++;
    let total = filtered;
    for (const n of registered.values()) total += n;
    total = Math.max(1, total);
    const r = (this.parameters.measurementSigma ** 2 * Math.max(1, filtered)) / (total * total);
    if (this.live.size >= this.parameters.maxMapVersions) {
      const [oldest, k] = [...this.live].sort((a, b) => a[0] - b[0])[0]!;
      this.frozen.set(oldest, [0, this.axes[0]!.removeBias(k), 0]);
      this.live.delete(oldest);
      for (const [v, index] of this.live) if (index > k) this.live.set(v, index - 1);
    }
    // The combination's indices after any pruning (a version pruned here counts as frozen: no term).
    const b = new Map<number, number>();
    if (filtered > 0) {
      b.set(0, filtered / total);
      b.set(1, (-(filtered / total) * (t - filteredMeanTime)));
    }
    for (const [v, n] of registered) {
      const k = this.live.get(v);
      if (k !== undefined) b.set(k, (b.get(k) ?? 0) + n / total);
    }
    this.live.set(id, this.axes[0]!.addCombination(b, r));
    return id;
  }

  /** The bias of a map version as a rotation vector (radians, world axes: yaw only): what a registration to it misses. */
  biasOf(version: number): [number, number, number] {
    const k = this.live.get(version);
    if (k !== undefined) return [0, this.axes[0]!.x[k]!, 0];
    return this.frozen.get(version) ?? [0, 0, 0];
  }

  /**
   * A registration to map version `version` at time t measured the image's offset z
   * (a rotation vector, radians, world axes: its orientation in the map's frame times
   * reported^-1); its yaw z[1] is the measurement. Returns false when the gate refused
   * it. An older measurement is taken at the filter's time, moved along the rate.
   */
  update(t: number, z: readonly number[], version: number): boolean {
    if (!z.every(Number.isFinite) || !Number.isFinite(t)) return false;
    const lag = this.time === null ? 0 : Math.min(0, t - this.time);
    this.advanceTo(t);
    const a = this.axes[0]!;
    const k = this.live.get(version) ?? -1;
    const frozen = k < 0 ? (this.frozen.get(version) ?? [0, 0, 0])[1] : 0;
    const r = this.parameters.measurementSigma ** 2;
    const yaw = z[1]! + frozen - a.x[1]! * lag;
    const { y, s } = a.innovation(yaw, k, r);
    if (y * y > this.parameters.gateSigmas ** 2 * s) {
      return false;
    }
    a.update(yaw, k, r);
    return true;
  }

  /**
   * The session's first frame time (seconds, on the frames' own clock): the prior
   * (theta = 0) holds then. Later calls change nothing. A live session's clock does not
   * start at 0; without this the prior would be predicted over the whole page's age.
   */
  startAt(t: number): void {
    if (this.time === null && Number.isFinite(t)) this.time = t;
  }

  private advanceTo(t: number): void {
    if (this.time !== null && t <= this.time) return;
    const dt = this.time === null ? t : t - this.time; // without startAt, the prior holds at t = 0
    const q = this.parameters.rateRandomWalk ** 2;
    for (const a of this.axes) a.predict(dt, q);
    this.time = t;
  }
}

/** exp of a rotation vector (radians) as a unit quaternion. */
export function rotationVectorToQuat(v: readonly number[]): Quat {
  const angle = Math.hypot(v[0]!, v[1]!, v[2]!);
  if (angle < 1e-12) return [0, 0, 0, 1];
  return quatFromAxisAngle([v[0]! / angle, v[1]! / angle, v[2]! / angle], angle);
}

/** log of a unit quaternion as a rotation vector (radians), the shorter way round. */
export function quatToRotationVector(q: readonly number[]): [number, number, number] {
  const s = q[3]! < 0 ? -1 : 1;
  const [x, y, z, w] = [s * q[0]!, s * q[1]!, s * q[2]!, s * q[3]!];
  const sinHalf = Math.hypot(x, y, z);
  if (sinHalf < 1e-12) return [2 * x, 2 * y, 2 * z];
  const angle = 2 * Math.atan2(sinHalf, w);
  return [(x / sinHalf) * angle, (y / sinHalf) * angle, (z / sinHalf) * angle];
}

/** The angle between two orientations (degrees). */
export function angleBetweenDegrees(a: readonly number[], b: readonly number[]): number {
  const d = Math.abs(a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]! + a[3]! * b[3]!);
  return (2 * Math.acos(Math.min(1, d))) / DEG;
}
