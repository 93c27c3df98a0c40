// Camera trajectories for synthetic sessions: true poses over time.
//   procedural: a person looking around a room while taking a few steps
//   euroc:      the real hand-held-rate EuRoC MAV V1_02 ground truth (fetched by set-up),
//               rescaled and re-centred to a room-sized walk
import { SplitMix64 } from '../../common/rng';
import { quatConjugate, quatFromAxisAngle, quatFromYawPitchRoll, quatMultiply, quatNormalize, quatSlerp } from '../../common/quat';
import type { Pose } from '../../common/camera';
import type { Quat, Vec3 } from '../../common/vec';

export interface Trajectory {
  durationSeconds: number;
  poseAt(t: number): Pose;
}

const EYE_HEIGHT = 1.5;

/**
 * Yaw sweeps (a steady turn plus back-and-forth looks, up to ~90 deg/s), pitch up to
 * the ceiling and down to the floor (+-65 deg), a little roll, and a few steps of
 * 0.5-2 m at walking speed (0.8 m/s, eased) between pauses, inside a 4 m room.
 * walk = false: the same looking around from one spot ('look-around').
 */
export function proceduralTrajectory(seed: number, durationSeconds: number, { walk = true } = {}): Trajectory {
  const rng = new SplitMix64(seed);
  const turn = (rng.uniform() < 0.5 ? -1 : 1) * rng.uniform(0.25, 0.4); // rad/s: a full turn every 16-25 s
  const sweeps = [0, 1].map(() => ({ amp: rng.uniform(0.4, 0.9), w: rng.uniform(0.3, 0.9), ph: rng.uniform(0, 2 * Math.PI) }));
  const pitches = [0, 1].map(() => ({ amp: rng.uniform(0.25, 0.45), w: rng.uniform(0.15, 0.5), ph: rng.uniform(0, 2 * Math.PI) }));
  const yaw0 = rng.uniform(0, 2 * Math.PI);
  // Steps: alternate pauses and short walks; positions clamped to the room.
  interface Segment { t0: number; t1: number; from: Vec3; to: Vec3 }
  const segments: Segment[] = [];
  let t = 0;
  let at: Vec3 = [0, EYE_HEIGHT, 0];
  while (t < durationSeconds) {
    const pause = rng.uniform(1, 4);
    segments.push({ t0: t, t1: t + pause, from: at, to: at });
    t += pause;
    const length = walk ? rng.uniform(0.5, 2) : 0;
    const heading = rng.uniform(0, 2 * Math.PI);
    const to: Vec3 = [Math.max(-2, Math.min(2, at[0] + length * Math.sin(heading))), EYE_HEIGHT, Math.max(-2, Math.min(2, at[2] - length * Math.cos(heading)))];
    const walkSeconds = Math.max(Math.hypot(to[0] - at[0], to[2] - at[2]) / 0.8, 0.5);
    segments.push({ t0: t, t1: t + walkSeconds, from: at, to });
    t += walkSeconds;
    at = to;
  }
  return {
    durationSeconds,
    poseAt(time: number): Pose {
      const s = segments.find((g) => time < g.t1) ?? segments[segments.length - 1]!;
      const a = Math.min(1, Math.max(0, (time - s.t0) / Math.max(s.t1 - s.t0, 1e-9)));
      const ease = a * a * (3 - 2 * a);
      const bob = 0.01 * Math.sin(2 * Math.PI * 1.8 * time) * (s.from === s.to ? 0 : 1);
      const position: Vec3 = [s.from[0] + (s.to[0] - s.from[0]) * ease, EYE_HEIGHT + bob, s.from[2] + (s.to[2] - s.from[2]) * ease];
      const yaw = yaw0 + turn * time + sweeps.reduce((v, k) => v + k.amp * Math.sin(k.w * time + k.ph), 0);
      const pitch = Math.max(-1.13, Math.min(1.13, pitches.reduce((v, k) => v + k.amp * Math.sin(k.w * time + k.ph), 0)));
      const roll = 0.06 * Math.sin(0.7 * time + yaw0);
      return { position, orientation: quatFromYawPitchRoll(yaw, pitch, roll) };
    },
  };
}

interface EurocSample {
  t: number;
  p: Vec3;
  q: Quat;
}

/** Parses the EuRoC ground-truth CSV (timestamp ns, p_RS_R xyz, q_RS_R wxyz, ...). */
export function parseEurocCsv(text: string): EurocSample[] {
  const out: EurocSample[] = [];
  let t0: bigint | null = null;
  for (const line of text.split('\n')) {
    if (!line || line.startsWith('#')) continue;
    const cols = line.split(',');
    if (cols.length < 8) throw new Error(`EuRoC CSV row has ${cols.length} columns, expected at least 8`);
    const ns = BigInt(cols[0]!.trim());
    t0 ??= ns;
    const v = cols.slice(1, 8).map(Number);
    if (!v.every(Number.isFinite)) throw new Error(`EuRoC CSV row at ${ns} ns has a non-numeric value`);
    out.push({ t: Number(ns - t0) / 1e9, p: [v[0]!, v[1]!, v[2]!], q: quatNormalize([v[4]!, v[5]!, v[6]!, v[3]!]) });
  }
  if (out.length < 2) throw new Error('EuRoC CSV has fewer than two samples');
  return out;
}

/**
 * The EuRoC motion as a hand-held camera: positions re-centred on the first sample,
 * converted from EuRoC's Z-up world to our Y-up one, scaled so the walk stays within
 * `roomRadius` metres horizontally at eye height; orientation is the real rotation
 * relative to the first sample, applied to a camera that starts level, looking down -Z.
 */
export function eurocTrajectory(samples: EurocSample[], durationSeconds: number, roomRadius = 1.5): Trajectory {
  const zUpToYUp = quatFromAxisAngle([1, 0, 0], -Math.PI / 2); // (x, y, z) -> (x, z, -y)
  const toYUp = (p: Vec3): Vec3 => [p[0], p[2], -p[1]];
  const first = samples[0]!;
  const p0 = toYUp(first.p);
  let maxR = 1e-9;
  for (const s of samples) {
    const p = toYUp(s.p);
    maxR = Math.max(maxR, Math.hypot(p[0] - p0[0], p[2] - p0[2]));
  }
  const scale = Math.min(1, roomRadius / maxR);
  const q0inv = quatConjugate(first.q);
  const duration = Math.min(durationSeconds, samples[samples.length - 1]!.t);
  return {
    durationSeconds: duration,
    poseAt(time: number): Pose {
      const t = Math.min(Math.max(time, 0), duration);
      let lo = 0;
      let hi = samples.length - 1;
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (samples[mid]!.t <= t) lo = mid;
        else hi = mid;
      }
      const a = samples[lo]!;
      const b = samples[hi]!;
      const w = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0;
      const pa = toYUp(a.p);
      const pb = toYUp(b.p);
      const p: Vec3 = [pa[0] + (pb[0] - pa[0]) * w, pa[1] + (pb[1] - pa[1]) * w, pa[2] + (pb[2] - pa[2]) * w];
      const relative = quatMultiply(quatSlerp(a.q, b.q, w), q0inv); // world-frame rotation since the start (Z-up)
      const relativeYUp = quatMultiply(quatMultiply(zUpToYUp, relative), quatConjugate(zUpToYUp));
      return {
        position: [(p[0] - p0[0]) * scale, EYE_HEIGHT + (p[1] - p0[1]) * scale, (p[2] - p0[2]) * scale],
        orientation: quatNormalize(relativeYUp),
      };
    },
  };
}
