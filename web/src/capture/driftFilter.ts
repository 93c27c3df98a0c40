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
// The measurements are registrations of kept images to a probe's map
// (rotation_registration.h). A map is a mosaic of the images it was built from, each
// placed with its own error (mosaicWeights.ts), so a registration of image j measures
// its offset relative to the images under its view: z_j - sum_k w_jk u_k = theta_j -
// sum_k w_jk theta_k + noise (u_k the offset the build used for image k, theta the true
// offsets). With theta(t_k) = theta(t) - rate (t - t_k) that is rate (t_j - tbar_j):
// a measurement of the rate over the time between the image and the images it was
// aligned with, and the rate with theta(0) = 0 fixes theta. (An earlier model gave each
// map one bias, its images' mean error; registrations to one map then erred by +0.2 to
// -0.45 degrees with the images under their views, and the filter with them.)
import { quatFromAxisAngle } from '../common/quat';
import type { Quat } from '../common/vec';

const DEG = Math.PI / 180;

export interface DriftFilterParameters {
  /** The tracker's per-image orientation jitter about each axis (radians): the eval's REALISTIC_POSES has 0.15 degrees. */
  jitterSigma: number;
  /** A registration's own error about each axis (radians): e2e/drift.spec.ts measures 0.03-0.08 degrees against a true map. */
  registrationSigma: number;
  /** The drift rate's random walk: its standard deviation grows by this per sqrt(second) (radians / s / sqrt(s)). */
  rateRandomWalk: number;
  /** The rate's prior standard deviation (radians / s): 10 degrees per minute is a poor tracker. */
  initialRateSigma: number;
  /** theta's prior standard deviation at the session's start (radians). */
  initialOffsetSigma: number;
  /** A measurement further than this many standard deviations of its innovation is refused (a false match). */
  gateSigmas: number;
  /** Beyond this many standard deviations a measurement's update is capped there (Huber; the graph model: offsetGraph.ts). */
  huberSigmas: number;
  /**
   * The graph model: a registration's variance is max(registrationSigma^2, this x its own
   * ECC estimate) per axis (rotation_registration.h: s^2 H^-1), so a view that pins an
   * axis weakly counts less; 0 takes registrationSigma for every registration.
   */
  eccVarianceGain: number;
}

export const DEFAULT_DRIFT_FILTER: DriftFilterParameters = {
  jitterSigma: 0.15 * DEG,
  registrationSigma: 0.05 * DEG,
  rateRandomWalk: 0.001 * DEG,
  initialRateSigma: 0.2 * DEG,
  initialOffsetSigma: 0.02 * DEG,
  gateSigmas: 4,
  huberSigmas: 2,
  eccVarianceGain: 0,
};

/**
 * The graph model's (offsetGraph.ts): a registration's error in a session, not against a
 * true map. The eval's trace measures the accepted registrations' own error at 0.04-0.18
 * degrees RMS over its auto scenes (parallax, the map's noise and fill, false matches)
 * against e2e's 0.03-0.08 on a true map; with 0.05 the graph trusted them too much (on
 * kiara procedural the phone engine's used median 0.342 against 0.300 with 0.15).
 */
export const GRAPH_DRIFT_FILTER: DriftFilterParameters = { ...DEFAULT_DRIFT_FILTER, registrationSigma: 0.15 * DEG };

/** The yaw drift: x = [theta, rate] at the filter's time, covariance P. */
export class DriftFilter {
  private x = [0, 0];
  private p: number[][];
  private time: number | null = null;

  constructor(readonly parameters: DriftFilterParameters = DEFAULT_DRIFT_FILTER) {
    this.p = [
      [parameters.initialOffsetSigma ** 2, 0],
      [0, parameters.initialRateSigma ** 2],
    ];
  }

  /** The filtered drift at time t as a rotation vector (radians, world axes: yaw only), extrapolated along the rate. */
  offsetAt(t: number): [number, number, number] {
    const dt = this.time === null ? 0 : t - this.time;
    return [0, this.x[0]! + this.x[1]! * dt, 0];
  }

  /** The filtered drift rate (radians / s, yaw). */
  get rate(): number {
    return this.x[1]!;
  }

  /** C(t): the world-frame correction, trueOrientation ~ C(t) * reported. */
  correctionAt(t: number): Quat {
    return rotationVectorToQuat(this.offsetAt(t));
  }

  /**
   * A registration at time t measured y = rate * spanSeconds + noise of `variance`
   * (radians^2): y = z_j - sum_k w_jk u_k (yaw), spanSeconds = t_j - sum_k w_jk t_k.
   * Returns false when the gate refused it (a false match).
   */
  update(t: number, y: number, spanSeconds: number, variance: number): boolean {
    if (![t, y, spanSeconds, variance].every(Number.isFinite) || variance <= 0) return false;
    this.advanceTo(t);
    const p = this.p;
    const innovation = y - this.x[1]! * spanSeconds;
    const ph = [p[0]![1]! * spanSeconds, p[1]![1]! * spanSeconds]; // P H^T, H = [0, span]
    const s = ph[1]! * spanSeconds + variance;
    if (innovation * innovation > this.parameters.gateSigmas ** 2 * s) return false;
    const gain = [ph[0]! / s, ph[1]! / s];
    this.x = [this.x[0]! + gain[0]! * innovation, this.x[1]! + gain[1]! * innovation];
    this.p = [
      [p[0]![0]! - gain[0]! * ph[0]!, p[0]![1]! - gain[0]! * ph[1]!],
      [p[1]![0]! - gain[1]! * ph[0]!, p[1]![1]! - gain[1]! * ph[1]!],
    ];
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

  /** F = [[1, dt], [0, 1]]; Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]] (a random walk on the rate). */
  private advanceTo(t: number): void {
    if (this.time !== null && t <= this.time) return;
    const dt = this.time === null ? t : t - this.time; // without startAt, the prior holds at t = 0
    const q = this.parameters.rateRandomWalk ** 2;
    const p = this.p;
    const p00 = p[0]![0]! + 2 * dt * p[0]![1]! + dt * dt * p[1]![1]! + (q * dt ** 3) / 3;
    const p01 = p[0]![1]! + dt * p[1]![1]! + (q * dt * dt) / 2;
    const p11 = p[1]![1]! + q * dt;
    this.x = [this.x[0]! + dt * this.x[1]!, this.x[1]!];
    this.p = [
      [p00, p01],
      [p01, p11],
    ];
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
