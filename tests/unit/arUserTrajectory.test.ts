// The AR-user trajectory (web/src/sources/synthetic/trajectory.ts): a person walking
// around an object they placed on the floor, looking at it, glancing up and around.
// Sampled at 10 Hz over 60 s: the object's place is where the app and eval put it
// (floorAhead of the first pose), the distance stays in 0.5-3 m, the object is in the
// horizontal field of view most of the time, there are glances up, the walk stays in the
// room, and everything follows from the seed.
import { describe, expect, it } from 'vitest';
import { quatConjugate, quatMultiply, quatRotate } from '../../web/src/common/quat';
import { floorAhead } from '../../web/src/render/placement';
import { syntheticConfigFromParams } from '../../web/src/sources/synthetic/configFromParams';
import { DEFAULT_SYNTHETIC } from '../../web/src/sources/synthetic/plan';
import { AR_OBJECT_CENTRE_HEIGHT, AR_ROOM_HALF_SIDE, arUserTrajectory } from '../../web/src/sources/synthetic/trajectory';

const SECONDS = 60;
const SEEDS = [1, 2, 3, 7, 12, 2026];
const deg = 180 / Math.PI;

function samples(seed: number) {
  const tr = arUserTrajectory(seed, SECONDS);
  const centre = [tr.object[0], AR_OBJECT_CENTRE_HEIGHT, tr.object[2]];
  return Array.from({ length: SECONDS * 10 + 1 }, (_, i) => {
    const t = i / 10;
    const pose = tr.poseAt(t);
    const p = pose.position;
    // The object's centre in camera coordinates (the camera looks down -Z).
    const c = quatRotate(quatConjugate(pose.orientation), [centre[0]! - p[0], centre[1]! - p[1], centre[2]! - p[2]]);
    const forward = quatRotate(pose.orientation, [0, 0, -1]);
    return {
      t,
      pose,
      distance: Math.hypot(p[0] - tr.object[0], p[2] - tr.object[2]),
      horizontalAngle: c[2] < 0 ? Math.abs(Math.atan2(c[0], -c[2])) * deg : 180,
      pitch: Math.asin(forward[1]) * deg,
    };
  });
}

describe('ar-user trajectory', () => {
  it('the object stands where the app and the eval place it: floorAhead of the first pose', () => {
    for (const seed of SEEDS) {
      const tr = arUserTrajectory(seed, SECONDS);
      const first = tr.poseAt(0);
      const placed = floorAhead(first).anchor;
      tr.object.forEach((v, i) => expect(v).toBeCloseTo(placed[i]!, 12));
      expect(tr.object[1]).toBe(0);
      expect(Math.hypot(first.position[0] - tr.object[0], first.position[2] - tr.object[2])).toBeCloseTo(1, 12);
      expect(first.position[1]).toBeCloseTo(1.5, 12);
    }
  });

  it('is deterministic per seed; another seed walks elsewhere', () => {
    const a = samples(5).map((s) => s.pose);
    expect(samples(5).map((s) => s.pose)).toEqual(a);
    const b = samples(6).map((s) => s.pose);
    expect(b).not.toEqual(a);
  });

  it('stays 0.5-3 m from the object, keeps it in the horizontal field of view >= 80% of the time, glances up, stays in the room', () => {
    const halfFov = DEFAULT_SYNTHETIC.hfovDegrees / 2;
    const figures: string[] = [];
    for (const seed of SEEDS) {
      const s = samples(seed);
      const distances = s.map((x) => x.distance);
      for (const d of distances) {
        expect(d).toBeGreaterThanOrEqual(0.5);
        expect(d).toBeLessThanOrEqual(3);
      }
      const inView = s.filter((x) => x.horizontalAngle <= halfFov).length / s.length;
      expect(inView).toBeGreaterThanOrEqual(0.8);
      // A glance up towards the ceiling or the sky at least once a minute.
      expect(Math.max(...s.map((x) => x.pitch))).toBeGreaterThan(30);
      // Looking at the object means looking down at it most of the time.
      expect(s.filter((x) => x.pitch < 0).length / s.length).toBeGreaterThan(0.7);
      for (const { pose } of s) {
        expect(Math.max(Math.abs(pose.position[0]), Math.abs(pose.position[2]))).toBeLessThanOrEqual(AR_ROOM_HALF_SIDE);
        expect(Math.abs(pose.position[1] - 1.5)).toBeLessThan(0.03);
        expect(Math.hypot(...pose.orientation)).toBeCloseTo(1, 12);
      }
      figures.push(`seed ${seed}: in view ${(100 * inView).toFixed(1)}%, distance ${Math.min(...distances).toFixed(2)}-${Math.max(...distances).toFixed(2)} m, highest pitch ${Math.max(...s.map((x) => x.pitch)).toFixed(0)} deg`);
    }
    console.log(`ar-user trajectory, 60 s at 10 Hz:\n  ${figures.join('\n  ')}`);
  });

  it('moves like a hand-held phone: walks, turns at most ~200 deg/s', () => {
    for (const seed of SEEDS) {
      const s = samples(seed);
      let travelled = 0;
      let fastest = 0;
      for (let i = 1; i < s.length; i++) {
        const a = s[i - 1]!.pose;
        const b = s[i]!.pose;
        travelled += Math.hypot(b.position[0] - a.position[0], b.position[2] - a.position[2]);
        const d = quatMultiply(b.orientation, quatConjugate(a.orientation));
        fastest = Math.max(fastest, (2 * Math.asin(Math.min(1, Math.hypot(d[0], d[1], d[2]))) * deg) / 0.1);
      }
      expect(travelled).toBeGreaterThan(5); // it walks around the object
      expect(fastest).toBeLessThan(220);
    }
  });

  it('is the URL trajectory=ar-user', () => {
    expect(syntheticConfigFromParams(new URLSearchParams('synthetic=lebombo_1k.hdr&trajectory=ar-user')).trajectory).toBe('ar-user');
  });
});
