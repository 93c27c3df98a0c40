// Camera trajectories for synthetic sessions: true poses over time.
//   procedural: a person looking around a room while taking a few steps
//   ar-user:    a person who placed an object on the floor, walking around it and
//               looking at it, with a glance up or around now and then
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

const smoothstep = (a: number) => {
  const x = Math.min(1, Math.max(0, a));
  return x * x * (3 - 2 * x);
};

/** Height of the placed object's centre above the floor (half of OBJECT_HEIGHT_METRES, 0.35 m). */
export const AR_OBJECT_CENTRE_HEIGHT = 0.17;
/** Half the side of the room the AR user walks in (the procedural walk's bounds, around the start). */
export const AR_ROOM_HALF_SIDE = 2;
/** How close to and far from the object the AR user stands (horizontal metres). */
export const AR_USER_DISTANCE = { min: 0.5, max: 3 } as const;

export interface ArUserTrajectory extends Trajectory {
  /** Where the object stands (floor, y = 0): 1 m ahead of the first pose, as floorAhead places it. */
  object: Vec3;
}

/**
 * An AR user who has placed an object on the floor 1 m ahead of where they stood and
 * now looks at it while walking slowly around it: arcs of 15-80 degrees about the object
 * at 0.25-0.5 m/s (eased, direction reversed now and then), each ending at a new
 * distance (0.5-3 m horizontally, mostly 0.6-1.6 m), with pauses of 0.8-3 s between
 * them; eye height 1.5 m with a small walking bob. The view points at the object's
 * centre (AR_OBJECT_CENTRE_HEIGHT) with a few degrees of slow aiming error and a little
 * hand shake. Every 6-15 s a glance of 1.5-3 s (longer for the widest turns, which
 * ease in and out at about 2.2 rad/s): up towards the ceiling or sky (pitch 40-75
 * degrees), sideways (60-110 degrees) or behind (130-165 degrees); at least every
 * other glance is up. The walk stays inside the procedural walk's room
 * (+-AR_ROOM_HALF_SIDE m around the start).
 *
 * The first pose stands at the origin at eye height, 1 m from the object, looking at its
 * centre with no error: floorAhead(poseAt(0)) (render/placement.ts: on the floor, 1 m
 * ahead of the horizontal view direction) is `object` (a unit test checks it).
 */
export function arUserTrajectory(seed: number, durationSeconds: number): ArUserTrajectory {
  const rng = new SplitMix64(seed);
  const yaw0 = rng.uniform(0, 2 * Math.PI);
  // The camera looks down -Z; yaw turns it about +Y: the horizontal view direction is (-sin, -cos).
  const object: Vec3 = [-Math.sin(yaw0), 0, -Math.cos(yaw0)];
  const centre: Vec3 = [object[0], AR_OBJECT_CENTRE_HEIGHT, object[2]];
  // The camera's place in polar coordinates about the object: (cos phi, sin phi) * r in (x, z).
  const phi0 = Math.atan2(-object[2], -object[0]);
  const wall = AR_ROOM_HALF_SIDE - 0.05;
  /** How far from the object the room lets the user stand in direction phi. */
  const roomRadius = (phi: number) => {
    const d = [Math.cos(phi), Math.sin(phi)];
    const o = [object[0], object[2]];
    let r = Infinity;
    for (let k = 0; k < 2; k++) if (Math.abs(d[k]!) > 1e-9) r = Math.min(r, ((d[k]! > 0 ? wall : -wall) - o[k]!) / d[k]!);
    return r;
  };
  // Mostly close (what an AR user does to look at an object), sometimes far.
  const drawRadius = () => (rng.uniform() < 0.85 ? rng.uniform(0.6, 1.6) : rng.uniform(1.6, AR_USER_DISTANCE.max));

  // The walk: pauses and eased arcs about the object.
  interface Move { t0: number; t1: number; phiA: number; phiB: number; rA: number; rB: number }
  const moves: Move[] = [];
  let t = 0;
  let phi = phi0;
  let r = 1;
  let direction = rng.uniform() < 0.5 ? -1 : 1;
  while (t < durationSeconds) {
    const pause = rng.uniform(0.8, 3);
    moves.push({ t0: t, t1: t + pause, phiA: phi, phiB: phi, rA: r, rB: r });
    t += pause;
    if (rng.uniform() < 0.3) direction = -direction;
    const dPhi = direction * rng.uniform(0.26, 1.4);
    const rB = drawRadius();
    const length = (Math.abs(dPhi) * (r + rB)) / 2 + Math.abs(rB - r);
    const seconds = Math.max(length / rng.uniform(0.25, 0.5), 1.2);
    moves.push({ t0: t, t1: t + seconds, phiA: phi, phiB: phi + dPhi, rA: r, rB });
    t += seconds;
    phi += dPhi;
    r = rB;
  }

  // Glances away: up, sideways or behind, eased in and out; after a glance around, the
  // next one is up (so a minute holds at least one look at the ceiling or sky).
  interface Glance { t0: number; t1: number; ramp: number; dYaw: number; pitch: number }
  const glances: Glance[] = [];
  const deg = Math.PI / 180;
  let lastUp = false;
  for (let g = rng.uniform(6, 15); g < durationSeconds; ) {
    const kind: number = lastUp ? rng.uniform() : 0;
    const side = rng.uniform() < 0.5 ? -1 : 1;
    const glance =
      kind < 0.3
        ? { dYaw: rng.uniform(-40, 40) * deg, pitch: rng.uniform(40, 75) * deg } // up: the ceiling, the sky
        : kind < 0.75
          ? { dYaw: side * rng.uniform(60, 110) * deg, pitch: rng.uniform(-5, 20) * deg } // sideways
          : { dYaw: side * rng.uniform(130, 165) * deg, pitch: rng.uniform(0, 25) * deg }; // behind
    lastUp = kind < 0.3;
    // Turning at about 2.2 rad/s on average (a head-and-phone turn; from looking down at
    // the object, about -55 degrees), then holding the view at least 0.3 s.
    const ramp = Math.max(0.4, Math.hypot(glance.dYaw, glance.pitch + 55 * deg) / 2.2);
    const seconds = Math.max(rng.uniform(1.5, 3), 2 * ramp + 0.3);
    glances.push({ t0: g, t1: g + seconds, ramp, ...glance });
    g += seconds + rng.uniform(6, 15);
  }

  // Aiming error (slow, a few degrees) and hand shake (fast, a fraction of a degree).
  const waves = (n: number, amp: [number, number], w: [number, number]) => Array.from({ length: n }, () => ({ amp: (rng.uniform(amp[0], amp[1]) * Math.PI) / 180, w: rng.uniform(w[0], w[1]), ph: rng.uniform(0, 2 * Math.PI) }));
  const aimYaw = waves(2, [1, 2], [0.2, 0.8]);
  const aimPitch = waves(2, [0.7, 1.5], [0.2, 0.8]);
  const shake = [0, 1, 2].map(() => waves(2, [0.1, 0.25], [12, 40]));
  const roll = waves(1, [1, 2.5], [0.2, 0.5]);
  const sum = (ws: typeof aimYaw, time: number) => ws.reduce((v, k) => v + k.amp * Math.sin(k.w * time + k.ph), 0);

  return {
    durationSeconds,
    object,
    poseAt(time: number): Pose {
      const m = moves.find((g) => time < g.t1) ?? moves[moves.length - 1]!;
      const a = (time - m.t0) / Math.max(m.t1 - m.t0, 1e-9);
      const e = smoothstep(a);
      const p = m.phiA + (m.phiB - m.phiA) * e;
      const radius = Math.max(AR_USER_DISTANCE.min, Math.min(m.rA + (m.rB - m.rA) * e, roomRadius(p), AR_USER_DISTANCE.max));
      const walking = m.phiA !== m.phiB ? Math.sin(Math.PI * Math.min(1, Math.max(0, a))) : 0;
      const position: Vec3 = [object[0] + radius * Math.cos(p), EYE_HEIGHT + 0.012 * Math.sin(2 * Math.PI * 1.8 * time) * walking, object[2] + radius * Math.sin(p)];
      // Looking at the object's centre; the errors fade in over the first second (the first pose is exact).
      const d = [centre[0] - position[0], centre[1] - position[1], centre[2] - position[2]];
      const settle = smoothstep(time);
      let yaw = Math.atan2(-d[0]!, -d[2]!) + settle * (sum(aimYaw, time) + sum(shake[0]!, time));
      let pitch = Math.atan2(d[1]!, Math.hypot(d[0]!, d[2]!)) + settle * (sum(aimPitch, time) + sum(shake[1]!, time));
      const g = glances.find((x) => time >= x.t0 && time < x.t1);
      if (g) {
        const w = Math.min(smoothstep((time - g.t0) / g.ramp), smoothstep((g.t1 - time) / g.ramp));
        yaw += w * g.dYaw;
        pitch += w * (g.pitch - pitch);
      }
      const rollAngle = settle * (sum(roll, time) + sum(shake[2]!, time));
      return { position, orientation: quatFromYawPitchRoll(yaw, Math.max(-1.4, Math.min(1.4, pitch)), rollAngle) };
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
