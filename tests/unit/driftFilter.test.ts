// The drift filter (web/src/capture/driftFilter.ts) against a simulated tracker whose
// yaw drifts at a known rate, measured as the capture measures it: registrations to map
// versions whose own bias is the mean error of the images they were built from. The
// truth of each quantity is known here, so each tolerance is a multiple of what the
// measurement noise allows (stated per test).
import { describe, expect, it } from 'vitest';
import { DriftFilter, angleBetweenDegrees, quatToRotationVector, rotationVectorToQuat } from '../../web/src/capture/driftFilter';
import { SplitMix64 } from '../../web/src/common/rng';

const DEG = Math.PI / 180;

/** A session: the truth theta(t) = rate t; maps built at buildTimes from the images before them; a registration every 0.5 s. */
function simulate(ratePerMinuteDeg: number, seconds: number, noiseDeg: number, seed: number, buildEvery = 10) {
  const rate = (ratePerMinuteDeg * DEG) / 60;
  const truth = (t: number) => rate * t;
  const rng = new SplitMix64(seed);
  const f = new DriftFilter();
  // The first map, from images at 0..2 s the filter corrected (it knew nothing yet: their
  // error is -theta(t_i), so the map's bias b = mean theta(t_i)).
  let times = [0, 0.5, 1, 1.5, 2];
  let bias = times.reduce((s, t) => s + truth(t) - f.offsetAt(t)[1], 0) / times.length;
  let version = f.newMapVersion(2, new Map(), times.length, 1);
  let registered: number[] = [];
  const errors: number[] = [];
  for (let t = 2.5; t <= seconds + 1e-9; t += 0.5) {
    // z = theta(t) - b + noise (the registration sees the image's jitter too: here one noise term).
    f.update(t, [0.01 * rng.normal(), truth(t) - bias + noiseDeg * DEG * rng.normal(), -0.02 * rng.normal()], version);
    registered.push(t);
    errors.push(Math.abs(f.offsetAt(t)[1] - truth(t)) / DEG);
    if (Math.abs(t % buildEvery) < 1e-9) {
      // A rebuild from the registered images: each took z + b^ (error b^ - b), so the new
      // map's bias is b - b^ (b^ read now, before the new version).
      const bHat = f.biasOf(version)[1];
      bias = bias - bHat;
      version = f.newMapVersion(t, new Map([[version, registered.length]]), 0);
      registered = [];
      times = [];
    }
  }
  return { f, truth, errors, bias, version };
}

describe('drift filter', () => {
  it('tracks a steady 3 and 10 deg/min yaw drift within 0.1 deg RMS after 20 s, through a first map biased by the early drift and rebuilds', () => {
    // Noise 0.15 deg per registration (the eval's jitter); after 20 s some 40 measurements
    // fix the offset to a few hundredths of a degree (one sigma; 0.1 is about 3 sigma).
    for (const perMinute of [3, 10]) {
      for (const seed of [1, 2, 3]) {
        const { errors } = simulate(perMinute, 60, 0.15, seed);
        const late = errors.slice(36); // t >= 20.5 s
        const rms = Math.sqrt(late.reduce((s, e) => s + e * e, 0) / late.length);
        console.log(`${perMinute} deg/min seed ${seed}: rms ${rms.toFixed(3)} max ${Math.max(...late).toFixed(3)}`);
        expect(rms, `${perMinute} deg/min, seed ${seed}`).toBeLessThan(0.1);
      }
    }
  });

  it('estimates the map bias, not only the difference: the first map is off by the drift of its images (0.167 deg here, so a filter without it would miss by that)', () => {
    const { f, truth, bias, version } = simulate(10, 40, 0.15, 4, 1000); // one map version all session
    // The first map's true bias: mean of 10 deg/min over 0..2 s = 0.167 deg.
    expect(bias / DEG).toBeCloseTo(10 / 60, 3);
    expect(Math.abs(f.biasOf(version)[1] - bias) / DEG).toBeLessThan(0.05);
    expect(Math.abs(f.offsetAt(40)[1] - truth(40)) / DEG).toBeLessThan(0.1);
  });

  it('refuses an implausible answer and keeps its estimate; pitch and roll are not drift', () => {
    const { f } = simulate(3, 20, 0.15, 6);
    const before = f.offsetAt(20.5)[1];
    expect(f.update(20.5, [0, before + 5 * DEG, 0], 1)).toBe(false);
    expect(f.offsetAt(20.5)[1]).toBe(before);
    const o = f.offsetAt(21);
    expect(o[0]).toBe(0);
    expect(o[2]).toBe(0);
    expect(f.update(21, [Number.NaN, 0, 0], 1)).toBe(false);
  });

  it('keeps a bounded state: old map versions freeze at their last estimate', () => {
    const f = new DriftFilter();
    const first = f.newMapVersion(1, new Map(), 5);
    f.update(2, [0, 0.001, 0], first);
    const kept = f.biasOf(first)[1];
    for (let i = 0; i < 40; i++) f.newMapVersion(3 + i, new Map(), 5);
    expect(f.biasOf(first)[1]).toBe(kept); // frozen, not lost
    expect(f.update(50, [0, 0.001, 0], first)).toBe(true); // still usable as a measurement
  });

  it("a session whose clock starts late (a live page's XR time) gives the same estimates once told its start", () => {
    const run = (t0: number) => {
      const f = new DriftFilter();
      f.startAt(t0);
      const v = f.newMapVersion(t0 + 2, new Map(), 5, t0 + 1);
      for (let t = 2.5; t <= 20; t += 0.5) f.update(t0 + t, [0, 0.001 * t - 0.001, 0], v);
      return [f.offsetAt(t0 + 20)[1], f.biasOf(v)[1]];
    };
    const [a, b] = [run(0), run(3600)];
    expect(b[0]).toBeCloseTo(a[0]!, 9);
    expect(b[1]).toBeCloseTo(a[1]!, 9);
    // Not told, the prior would be predicted over the hour: a different (wrong) answer.
    const f = new DriftFilter();
    const v = f.newMapVersion(3602, new Map(), 5, 3601);
    for (let t = 2.5; t <= 20; t += 0.5) f.update(3600 + t, [0, 0.001 * t - 0.001, 0], v);
    expect(Math.abs(f.offsetAt(3620)[1] - a[0]!)).toBeGreaterThan(1e-4);
  });

  it('rotation vectors and quaternions round-trip, and angles are in degrees', () => {
    for (const v of [[0.01, -0.02, 0.03], [1, 0, 0], [0, 2.5, 0.1], [0, 0, 0]]) {
      const back = quatToRotationVector(rotationVectorToQuat(v));
      v.forEach((x, i) => expect(back[i]!).toBeCloseTo(x, 12));
    }
    expect(angleBetweenDegrees(rotationVectorToQuat([0, 0.5 * DEG, 0]), [0, 0, 0, 1])).toBeCloseTo(0.5, 9);
  });
});
