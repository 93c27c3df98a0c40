// Guidance, not a ritual: where the object's probe lacks data, as a hint ("look up",
// "turn left") towards the largest region of direction cones without images. Plain
// data in (the core's images per cone and its cone directions), text out.
import type { Vec3 } from '../common/vec';

/** Empty cones within this angle of each other count as one missing region. */
const REGION_DEGREES = 50;

export interface CoverageHint {
  /** Unit world direction of the largest missing region's centre. */
  direction: Vec3;
  /** Share of the 54 cones that region holds. */
  share: number;
  text: string;
}

/**
 * imagesByCone: images kept per cone (54); coneDirections: 54 x 3 unit directions;
 * view: the camera's world view direction. Null when every cone has an image.
 */
export function coverageHint(imagesByCone: readonly number[], coneDirections: readonly number[], view: Vec3): CoverageHint | null {
  const dir = (k: number): Vec3 => [coneDirections[3 * k]!, coneDirections[3 * k + 1]!, coneDirections[3 * k + 2]!];
  const empty = imagesByCone.map((n, k) => (n === 0 ? k : -1)).filter((k) => k >= 0);
  if (empty.length === 0) return null;
  const cosRegion = Math.cos((REGION_DEGREES * Math.PI) / 180);
  let best: { members: number[]; centre: number } | null = null;
  for (const k of empty) {
    const a = dir(k);
    const members = empty.filter((m) => {
      const b = dir(m);
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] >= cosRegion;
    });
    if (!best || members.length > best.members.length) best = { members, centre: k };
  }
  const sum = best!.members.reduce<Vec3>((s, m) => { const d = dir(m); return [s[0] + d[0], s[1] + d[1], s[2] + d[2]]; }, [0, 0, 0]);
  const len = Math.hypot(...sum) || 1;
  const direction: Vec3 = [sum[0] / len, sum[1] / len, sum[2] / len];
  return { direction, share: best!.members.length / imagesByCone.length, text: hintText(direction, view) };
}

/** Words for turning from `view` towards `target` (world, Y up). */
export function hintText(target: Vec3, view: Vec3): string {
  if (target[1] > 0.7) return 'look up';
  if (target[1] < -0.7) return 'look down';
  // Horizontal turn: the signed angle from the view's heading to the target's, about +Y.
  const yaw = (v: Vec3) => Math.atan2(-v[0], -v[2]); // 0 looking down -Z, positive turning left
  let turn = ((yaw(target) - yaw(view)) * 180) / Math.PI;
  turn = ((turn + 540) % 360) - 180;
  const vertical = target[1] > 0.35 ? ' and up' : target[1] < -0.35 ? ' and down' : '';
  if (Math.abs(turn) < 30) return `look ahead${vertical}`;
  if (Math.abs(turn) > 135) return `turn around${vertical}`;
  return `${turn > 0 ? 'turn left' : 'turn right'}${vertical}`;
}
