// The drift estimate (web/src/capture/driftFilter.ts, driftEstimator.ts) against a
// simulated tracker whose yaw drifts at a known rate with per-image jitter, measured as
// the capture measures it: registrations to maps that are mosaics of the images they
// were built from, each image placed with the estimate it had at its build, so a
// registration is aligned with the images under its view (mosaicWeights.ts). The truth
// of each quantity is known here, so each tolerance is a multiple of what the
// measurement noise allows (stated per test).
import { describe, expect, it } from 'vitest';
import { DEFAULT_DRIFT_FILTER, DriftFilter, GRAPH_DRIFT_FILTER, type DriftFilterParameters, angleBetweenDegrees, quatToRotationVector, rotationVectorToQuat } from '../../web/src/capture/driftFilter';
import { type BuildImage, DriftEstimator, type DriftModel } from '../../web/src/capture/driftEstimator';
import { MAX_IMAGE_STATES, MAX_KNOT_STATES, OffsetGraph } from '../../web/src/capture/offsetGraph';
import { SplitMix64 } from '../../web/src/common/rng';
import type { Quat } from '../../web/src/common/vec';

const DEG = Math.PI / 180;
const INTRINSICS = { fx: 250, fy: 250, cx: 160, cy: 120, width: 320, height: 240 };

interface SimImage {
  imageId: number;
  timestampSeconds: number;
  reportedOrientation: Quat;
  /** The true yaw offset: drift plus jitter (radians). */
  truth: number;
  registered: boolean;
}

/**
 * A session: truth theta(t) = rate t plus 0.15-degree jitter per image, an image every
 * 0.5 s (reported orientation: identity, so an image's offset is its orientation). A map
 * is rebuilt every `buildEvery` s from all images so far, each placed with its estimate
 * then; each new image is registered to the latest map, aligned with 1-3 of its images
 * (random shares), measured with 0.03-degree registration noise.
 */
function simulate(ratePerMinuteDeg: number, seconds: number, seed: number, buildEvery = 10, model: DriftModel = 'independent', falseMatch?: { atSeconds: number; errorDeg: number; parameters: DriftFilterParameters }, driftAt?: (t: number) => number) {
  const rate = (ratePerMinuteDeg * DEG) / 60;
  const drift = driftAt ?? ((t: number) => rate * t);
  const rng = new SplitMix64(seed);
  const est = new DriftEstimator(undefined, undefined, model, falseMatch?.parameters);
  est.drift.startAt(0); // the session's first frame (the capture calls it every frame)
  const images: SimImage[] = [];
  const add = (t: number) => {
    const img: SimImage = { imageId: images.length, timestampSeconds: t, reportedOrientation: [0, 0, 0, 1], truth: drift(t) + 0.15 * DEG * rng.normal(), registered: false };
    images.push(img);
    return img;
  };
  const placed = new Map<number, number>(); // image id -> yaw the latest build used
  let version = 0;
  let members: SimImage[] = [];
  const build = () => {
    members = [...images];
    const built: BuildImage[] = members.map((img) => {
      const q = est.orientationOf(img, img.registered);
      placed.set(img.imageId, quatToRotationVector(q)[1]);
      return { ...img, builtOrientation: q, worldFromCamera: { orientation: q }, intrinsics: INTRINSICS, exposureSeconds: 0.01, distanceMetres: 0 };
    });
    version = est.newMapVersion(built);
  };
  for (let t = 0; t <= 2 + 1e-9; t += 0.5) add(t);
  build();
  const driftErrors: number[] = [];
  for (let t = 2.5; t <= seconds + 1e-9; t += 0.5) {
    const img = add(t);
    // Aligned with 1-3 images of the map: z = theta_j + sum w (u_k - theta_k) + noise.
    const count = 1 + Math.floor(rng.uniform() * 3);
    const shares = new Float64Array(members.length);
    for (let c = 0; c < count; c++) shares[Math.floor(rng.uniform() * members.length)]! += 1 / count;
    let z = img.truth + 0.03 * DEG * rng.normal() + (falseMatch && Math.abs(t - falseMatch.atSeconds) < 1e-9 ? falseMatch.errorDeg * DEG : 0);
    shares.forEach((w, k) => (z += w * (placed.get(members[k]!.imageId)! - members[k]!.truth)));
    img.registered = est.apply(img, version, shares, [0, z, 0]) === 'accepted';
    driftErrors.push(Math.abs(est.drift.offsetAt(t)[1] - drift(t)) / DEG);
    if (Math.abs(t % buildEvery) < 1e-9) build();
  }
  const imageErrors = images.map((img) => Math.abs(est.offsetOf(img, img.registered)[1] - img.truth) / DEG);
  return { est, images, driftErrors, imageErrors, rate };
}

const median = (v: number[]) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)]!;

describe('drift estimate', () => {
  it('tracks a steady 3 and 10 deg/min yaw drift within 0.1 deg RMS after 20 s, through maps that are mosaics of images placed with their estimates then', () => {
    // Each registration's noise is mostly the jitter of the images it is aligned with
    // (0.15 deg / sqrt(1..3)); after 20 s some 40 of them fix the rate, and theta with
    // it, to a few hundredths of a degree (one sigma; 0.1 is about 3 sigma).
    for (const perMinute of [3, 10]) {
      for (const seed of [1, 2, 3]) {
        const { driftErrors } = simulate(perMinute, 60, seed);
        const late = driftErrors.slice(36); // t >= 20.5 s
        const rms = Math.sqrt(late.reduce((s, e) => s + e * e, 0) / late.length);
        expect(rms, `${perMinute} deg/min, seed ${seed}`).toBeLessThan(0.1);
      }
    }
  });

  it("a registered image's own offset corrects its jitter: its median error is below the jitter's own (the filtered drift alone leaves that)", () => {
    // The filtered drift alone leaves each image its jitter: median |N(0, 0.15)| = 0.10 deg.
    // A registered one is left with the registration noise (0.03) and the unregistered
    // first map's jitter, averaged over the 1-3 images it was aligned with and passed on.
    // Pooled over 10 sessions (one session's median moves by about 0.1 of itself).
    const registered: number[] = [];
    const filteredOnly: number[] = [];
    for (let seed = 1; seed <= 10; seed++) {
      const { images, imageErrors, est } = simulate(3, 60, seed);
      images.forEach((img, i) => {
        if (!img.registered) return;
        registered.push(imageErrors[i]!);
        filteredOnly.push(Math.abs(est.drift.offsetAt(img.timestampSeconds)[1] - img.truth) / DEG);
      });
    }
    expect(registered.length).toBeGreaterThan(1000);
    console.log(`registered images' yaw error, median: ${median(registered).toFixed(3)} deg; the filtered drift alone ${median(filteredOnly).toFixed(3)} deg`);
    expect(median(registered)).toBeLessThan(0.85 * median(filteredOnly));
  });

  it("the graph model, which knows registrations aligned with the same images share their jitter, beats taking each registration's noise as its own", () => {
    // Pooled over 10 sessions: the images' yaw error (median) and the drift's late RMS.
    const pooled = (model: DriftModel) => {
      const errors: number[] = [];
      let sq = 0;
      let n = 0;
      for (let seed = 1; seed <= 10; seed++) {
        const { imageErrors, driftErrors } = simulate(3, 60, seed, 10, model);
        errors.push(...imageErrors);
        for (const e of driftErrors.slice(36)) (sq += e * e), n++;
      }
      return { median: median(errors), driftRms: Math.sqrt(sq / n) };
    };
    const graph = pooled('graph');
    const independent = pooled('independent');
    console.log(`images' yaw error median: graph ${graph.median.toFixed(3)}, independent ${independent.median.toFixed(3)} deg; drift RMS after 20 s: ${graph.driftRms.toFixed(3)}, ${independent.driftRms.toFixed(3)} deg`);
    expect(graph.median).toBeLessThan(independent.median);
    expect(graph.driftRms).toBeLessThan(independent.driftRms);
  });

  it('a false match the gate lets through moves the estimate as little as one at huberSigmas would (Huber), not by all of its error', () => {
    // One registration at 10 s is off by 0.4 deg with a registration error of 0.05 deg
    // assumed: inside the gate (4 sigma of its innovation, about 0.11 deg there), some 3.6
    // sigma out; and by 0.6 deg with the graph's own 0.15 (GRAPH_DRIFT_FILTER), where the
    // innovation's sigma is larger. Without the cap the drift takes its share of the
    // error; capped at 2 sigma, less. Measured right after it (10 s), against the same
    // session without the false match, over 5 seeds.
    const shift = (base: DriftFilterParameters, errorDeg: number, huberSigmas: number) => {
      let sum = 0;
      for (let seed = 1; seed <= 5; seed++) {
        const parameters = { ...base, huberSigmas };
        const clean = simulate(3, 10, seed, 10, 'graph', { atSeconds: -1, errorDeg: 0, parameters });
        const hit = simulate(3, 10, seed, 10, 'graph', { atSeconds: 10, errorDeg, parameters });
        expect(hit.images.at(-1)!.registered, 'the false match is accepted (inside the gate)').toBe(true);
        sum += Math.abs(hit.est.drift.offsetAt(10)[1] - clean.est.drift.offsetAt(10)[1]) / DEG;
      }
      return sum / 5;
    };
    for (const [name, base, errorDeg] of [['0.05 deg', DEFAULT_DRIFT_FILTER, 0.4], ['GRAPH_DRIFT_FILTER', GRAPH_DRIFT_FILTER, 0.6]] as const) {
      const capped = shift(base, errorDeg, 2);
      const uncapped = shift(base, errorDeg, Number.POSITIVE_INFINITY);
      console.log(`${name}: drift moved by a ${errorDeg}-degree false match: ${capped.toFixed(3)} deg capped at 2 sigma, ${uncapped.toFixed(3)} uncapped`);
      expect(uncapped, name).toBeGreaterThan(0.05);
      expect(capped, name).toBeLessThan(0.8 * uncapped);
    }
  });

  it("the graph keeps every time's drift (knots): as the drift's rate changes, old images follow the drift at their time, not the latest rate", () => {
    // The rate from 3 to 2 deg/min over 60 s (a tracker's drift is not one line; a 2 sigma
    // change of the rate's random walk over that minute). A (theta, rate) filter at the
    // latest time puts old images on the latest line, back-extrapolated (0.5 degrees off
    // at t = 0 here): that gave a median of 0.224 degrees. The knots follow the bend;
    // left is the jitter's share (0.06 on the steady drift above) and the prior's pull
    // towards a line (it takes this bend as unlikely): 0.109. 0.15 is between the two.
    // Pooled over 5 sessions.
    const rate = (3 * DEG) / 60;
    const bending = (t: number) => rate * t - (rate / 120) * t * t;
    const errors: number[] = [];
    for (let seed = 1; seed <= 5; seed++) errors.push(...simulate(3, 60, seed, 10, 'graph', undefined, bending).imageErrors);
    errors.sort((a, b) => a - b);
    console.log(`a drift whose rate goes from 3 to 2 deg/min: images' yaw error median ${median(errors).toFixed(3)}, p90 ${errors[Math.floor(0.9 * errors.length)]!.toFixed(3)} deg`);
    expect(median(errors)).toBeLessThan(0.15);
  });

  it('a long session keeps the graph bounded (the oldest images and drift knots marginalized) and keeps tracking', () => {
    // 300 s: 600 images, over MAX_IMAGE_STATES, and 61 knots, over MAX_KNOT_STATES; the
    // late drift RMS within the same 0.1 deg.
    const { est, driftErrors, imageErrors } = simulate(3, 300, 7, 10, 'graph');
    console.log(`300 s: images' yaw error median ${median(imageErrors).toFixed(3)}, after 150 s ${median(imageErrors.slice(300)).toFixed(3)} deg`);
    const late = driftErrors.slice(36);
    expect(Math.sqrt(late.reduce((s, e) => s + e * e, 0) / late.length)).toBeLessThan(0.1);
    expect(est.graphImageStates).toBe(MAX_IMAGE_STATES);
    expect(est.graphKnotStates).toBe(MAX_KNOT_STATES);
  });

  it('registrations aligned with an image whose state was given up share its error again: it comes back as a state, not as noise of each their own', () => {
    // Image 0 (placed 0.3 deg off: J_0 = -0.3 relative to how it was placed) loses its
    // state to MAX_IMAGE_STATES newer images, then 20 images with no error of their own
    // are registered aligned with it alone: y_j = J_j - J_0 = +0.3 (no noise). Sharing
    // J_0 the graph puts the common 0.3 on it (prior and registration error both 0.15
    // deg, so each y_j has 2 sigma^2 on J_0): J_0 = -0.3 (K/2) / (1 + K/2) = -0.273 and
    // each J_j (0.3 - 0.273) / 2 = 0.014. Taken as independent noise each J_j would take
    // 0.3 sigma^2 / (3 sigma^2) = 0.1 (the code before: 0.100). The axis without drift: no knots.
    const graph = new OffsetGraph(GRAPH_DRIFT_FILTER, false);
    graph.ensure(0);
    for (let id = 1; id <= MAX_IMAGE_STATES; id++) graph.ensure(id);
    expect(graph.imageStates).toBe(MAX_IMAGE_STATES);
    const errors: number[] = [];
    for (let j = 0; j < 20; j++) {
      const id = 1000 + j;
      expect(graph.measure(id, 10 + j, 0.3 * DEG, [{ imageId: 0, timestampSeconds: 0, share: 1 }])).toBe(true);
    }
    for (let j = 0; j < 20; j++) errors.push(Math.abs(graph.jitterOf(1000 + j)) / DEG);
    console.log(`aligned with a marginalized image: the images' own offsets ${median(errors).toFixed(3)} deg (median), the image's ${(graph.jitterOf(0) / DEG).toFixed(3)}`);
    expect(median(errors)).toBeLessThan(0.03);
    expect(graph.jitterOf(0) / DEG).toBeLessThan(-0.25);
  });

  it('registrations to one map whose views fall on different images each find their own image: not the map-wide mean error', () => {
    // A map of two images placed 0.6 deg apart in error (+0.3 and -0.3 deg); images aligned
    // with one or the other. The mean model would put every registered image 0.3 deg off.
    const est = new DriftEstimator();
    const image = (id: number, t: number, yaw: number): BuildImage => {
      const q = rotationVectorToQuat([0, yaw, 0]);
      return { imageId: id, timestampSeconds: t, builtOrientation: q, worldFromCamera: { orientation: q }, reportedOrientation: [0, 0, 0, 1], intrinsics: INTRINSICS, exposureSeconds: 0.01, distanceMetres: 0 };
    };
    // Truth 0 (no drift): the two map images are placed at +0.3 and -0.3 deg.
    const version = est.newMapVersion([image(0, 0, 0.3 * DEG), image(1, 0, -0.3 * DEG)]);
    const results: number[] = [];
    for (let j = 0; j < 8; j++) {
      const img = { imageId: 10 + j, timestampSeconds: 1 + j * 0.1, reportedOrientation: [0, 0, 0, 1] as Quat };
      const onFirst = j % 2 === 0;
      const z = onFirst ? 0.3 * DEG : -0.3 * DEG; // the true offset 0 plus the placed error of the image it is aligned with
      expect(est.apply(img, version, onFirst ? [1, 0] : [0, 1], [0, z, 0])).toBe('accepted');
      results.push(Math.abs(est.offsetOf(img, true)[1]) / DEG);
    }
    // Exact data: the only error is the filter's rate from these measurements (none: z - u = 0).
    for (const e of results) expect(e).toBeLessThan(1e-9);
  });

  it('refuses an implausible answer and keeps its estimate; pitch and roll are not drift; a pruned or unknown version is refused', () => {
    const { est, images } = simulate(3, 20, 6);
    const before = est.drift.offsetAt(20.5)[1];
    const version = est.newMapVersion([{ ...images[0]!, builtOrientation: null, worldFromCamera: { orientation: [0, 0, 0, 1] }, intrinsics: INTRINSICS, exposureSeconds: 0.01, distanceMetres: 0 }]);
    const img = { imageId: 999, timestampSeconds: 20.5, reportedOrientation: [0, 0, 0, 1] as Quat };
    expect(est.apply(img, version, [1], [0, before + 5 * DEG, 0])).toBe('implausible');
    expect(est.drift.offsetAt(20.5)[1]).toBe(before);
    const o = est.drift.offsetAt(21);
    expect(o[0]).toBe(0);
    expect(o[2]).toBe(0);
    expect(new DriftFilter().update(21, Number.NaN, 1, 1e-6)).toBe(false);
    expect(est.apply(img, 12345, [1], [0, before, 0])).toBe('version gone');
  });

  it("a session whose clock starts late (a live page's XR time) gives the same estimates once told its start", () => {
    const run = (t0: number, told: boolean) => {
      const f = new DriftFilter();
      if (told) f.startAt(t0);
      // A 3.6 deg/min drift measured over 2 s spans.
      for (let t = 2.5; t <= 20; t += 0.5) f.update(t0 + t, 0.001 * 2, 2, (0.2 * DEG) ** 2);
      return f.offsetAt(t0 + 20)[1];
    };
    expect(run(3600, true)).toBeCloseTo(run(0, true), 9);
    // Not told, the prior would be predicted over the hour: a different (wrong) answer.
    expect(Math.abs(run(3600, false) - run(0, true))).toBeGreaterThan(1e-4);
  });

  it('rotation vectors and quaternions round-trip, and angles are in degrees', () => {
    for (const v of [[0.01, -0.02, 0.03], [1, 0, 0], [0, 2.5, 0.1], [0, 0, 0]]) {
      const back = quatToRotationVector(rotationVectorToQuat(v));
      v.forEach((x, i) => expect(back[i]!).toBeCloseTo(x, 12));
    }
    expect(angleBetweenDegrees(rotationVectorToQuat([0, 0.5 * DEG, 0]), [0, 0, 0, 1])).toBeCloseTo(0.5, 9);
  });
});

describe("a registration's own ECC variance", () => {
  it('goes from the camera frame (OpenCV axes) to the world axes of the offset', async () => {
    const { worldAxisVariances } = await import('../../web/src/capture/driftCorrection');
    const cov = [1, 0, 0, 0, 2, 0, 0, 0, 3]; // x, y, z of the OpenCV camera
    expect(worldAxisVariances([0, 0, 0, 1], cov).map((v) => Math.round(v * 1e9) / 1e9)).toEqual([1, 2, 3]);
    // Turned 90 degrees about world y: the camera's x looks along world -z, its z (OpenCV forward = GL -z) along world -x.
    const yaw90: Quat = [0, Math.SQRT1_2, 0, Math.SQRT1_2];
    expect(worldAxisVariances(yaw90, cov).map((v) => Math.round(v * 1e9) / 1e9)).toEqual([3, 2, 1]);
  });

  it('with eccVarianceGain, a registration the ECC says is weak moves the drift less (and not at all differently with gain 0)', () => {
    const move = (gain: number, variance: number | null) => {
      // An axis without drift: the measurement moves the image's own jitter state.
      const g = new OffsetGraph({ ...GRAPH_DRIFT_FILTER, eccVarianceGain: gain }, false);
      g.measure(1, 10, 0.2 * (Math.PI / 180), [], variance);
      return Math.abs(g.jitterOf(1));
    };
    const strong = (0.01 * Math.PI) / 180;
    const weak = (1 * Math.PI) / 180;
    expect(move(1, weak ** 2)).toBeLessThan(0.5 * move(1, strong ** 2));
    expect(move(1, strong ** 2)).toBe(move(1, null)); // below registrationSigma: the floor holds
    expect(move(0, weak ** 2)).toBe(move(0, null));
  });
});
