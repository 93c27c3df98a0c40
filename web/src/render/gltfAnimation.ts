// Poses a glTF model at a time of one of its animations (glTF 2.0, 3.11): samples each
// channel (STEP, LINEAR with spherical interpolation of rotations, CUBICSPLINE Hermite
// splines, Appendix C), composes the node hierarchy, then deforms each primitive on the
// CPU by its morph targets (base + sum w_i delta_i, 3.7.2.2) and its skin (sum over four
// joints of w_j jointWorld_j inverseBind_j, 3.7.3). Runs on the render path at the
// frame rate, never in capture; the loader's primitives stay the rest pose.
// Skinned vertices come out in the scene's space: the skinned mesh node's own transform is
// ignored (3.7.3.3), as three.js does (bind matrix identity, AttachedBindMode). Weights are
// normalised to sum 1 (three.js's normalizeSkinWeights; a vertex without any: joint 0).
import type { GltfAnimationChannelData, GltfPrimitiveData, GltfSceneData } from '../core/lumicap_core';
import { type Mat4, multiply } from './cameraMatrices';

export interface GltfPose {
  /** Per primitive: its world matrix (identity for a skinned one: its vertices are posed in scene space). */
  worldFromModel: Float32Array[];
  /** Per primitive: posed positions, normals and tangents (xyzw), or null when only its matrix moves. */
  positions: Array<Float32Array | null>;
  normals: Array<Float32Array | null>;
  tangents: Array<Float32Array | null>;
}

const IDENTITY = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

/** T R S as a column-major matrix (rotation a unit quaternion x, y, z, w). */
export function composeTrs(t: ArrayLike<number>, q: ArrayLike<number>, s: ArrayLike<number>): Mat4 {
  const [x, y, z, w] = [q[0]!, q[1]!, q[2]!, q[3]!];
  const m = new Float32Array(16);
  m[0] = (1 - 2 * (y * y + z * z)) * s[0]!;
  m[1] = 2 * (x * y + z * w) * s[0]!;
  m[2] = 2 * (x * z - y * w) * s[0]!;
  m[4] = 2 * (x * y - z * w) * s[1]!;
  m[5] = (1 - 2 * (x * x + z * z)) * s[1]!;
  m[6] = 2 * (y * z + x * w) * s[1]!;
  m[8] = 2 * (x * z + y * w) * s[2]!;
  m[9] = 2 * (y * z - x * w) * s[2]!;
  m[10] = (1 - 2 * (x * x + y * y)) * s[2]!;
  m[12] = t[0]!;
  m[13] = t[1]!;
  m[14] = t[2]!;
  m[15] = 1;
  return m;
}

/** Shortest-arc spherical interpolation of unit quaternions (glTF 2.0, Appendix C). */
export function slerp(a: ArrayLike<number>, b: ArrayLike<number>, t: number, out: Float64Array): Float64Array {
  let dot = a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]! + a[3]! * b[3]!;
  const sign = dot < 0 ? -1 : 1;
  dot *= sign;
  let wa: number, wb: number;
  if (dot > 0.9995) {
    wa = 1 - t;  // nearly parallel: linear, then normalised
    wb = t;
  } else {
    const theta = Math.acos(dot);
    wa = Math.sin((1 - t) * theta) / Math.sin(theta);
    wb = Math.sin(t * theta) / Math.sin(theta);
  }
  for (let k = 0; k < 4; k++) out[k] = wa * a[k]! + sign * wb * b[k]!;
  const n = Math.hypot(out[0]!, out[1]!, out[2]!, out[3]!);
  for (let k = 0; k < 4; k++) out[k] = out[k]! / n;
  return out;
}

/** A channel's value at `seconds` (clamped to its keyframes), into `out` (components long). */
export function sampleChannel(c: GltfAnimationChannelData, seconds: number, out: Float64Array): Float64Array {
  const { times, values, components: n } = c;
  const cubic = c.interpolation === 'CUBICSPLINE';
  const stride = cubic ? 3 * n : n;
  const at = (key: number, part: number, k: number) => values[key * stride + (cubic ? part * n : 0) + k]!;  // part: 0 in-tangent, 1 value, 2 out-tangent
  const last = times.length - 1;
  if (seconds <= times[0]! || last === 0) {
    for (let k = 0; k < n; k++) out[k] = at(0, 1, k);
    return out;
  }
  if (seconds >= times[last]!) {
    for (let k = 0; k < n; k++) out[k] = at(last, 1, k);
    return out;
  }
  let lo = 0;
  let hi = last;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid]! <= seconds) lo = mid;
    else hi = mid;
  }
  const dt = times[hi]! - times[lo]!;
  const u = (seconds - times[lo]!) / dt;
  if (c.interpolation === 'STEP') {
    for (let k = 0; k < n; k++) out[k] = at(lo, 1, k);
  } else if (cubic) {
    const u2 = u * u;
    const u3 = u2 * u;
    for (let k = 0; k < n; k++) {
      out[k] = (2 * u3 - 3 * u2 + 1) * at(lo, 1, k) + (u3 - 2 * u2 + u) * dt * at(lo, 2, k) + (-2 * u3 + 3 * u2) * at(hi, 1, k) + (u3 - u2) * dt * at(hi, 0, k);
    }
    if (c.path === 'rotation') {
      const len = Math.hypot(out[0]!, out[1]!, out[2]!, out[3]!);
      for (let k = 0; k < 4; k++) out[k] = out[k]! / len;
    }
  } else if (c.path === 'rotation') {
    const a = values.subarray(lo * 4, lo * 4 + 4);
    const b = values.subarray(hi * 4, hi * 4 + 4);
    slerp(a, b, u, out);
  } else {
    for (let k = 0; k < n; k++) out[k] = at(lo, 1, k) * (1 - u) + at(hi, 1, k) * u;
  }
  return out;
}

export class GltfAnimator {
  constructor(private readonly scene: GltfSceneData) {}

  /** The model's animations, for the page's player. */
  get clips(): Array<{ name: string; durationSeconds: number }> {
    return this.scene.animations.map((a) => ({ name: a.name, durationSeconds: a.durationSeconds }));
  }

  /** Whether any primitive moves or deforms when posed. */
  get animated(): boolean {
    return this.scene.animations.some((a) => a.channels.length > 0);
  }

  /** The pose at `seconds` into animation `clip` (clamped to its keyframes; the caller loops). */
  pose(clip: number, seconds: number): GltfPose {
    const anim = this.scene.animations[clip];
    if (!anim) throw new Error(`the model has no animation ${clip}`);
    const t = this.scene.nodes.map((n) => Float64Array.from(n.translation));
    const r = this.scene.nodes.map((n) => Float64Array.from(n.rotation));
    const s = this.scene.nodes.map((n) => Float64Array.from(n.scale));
    const w = this.scene.nodes.map((n) => Float64Array.from(n.weights));
    const local: Array<Mat4 | null> = this.scene.nodes.map(() => null);
    for (const c of anim.channels) {
      const target = c.path === 'translation' ? t[c.node]! : c.path === 'rotation' ? r[c.node]! : c.path === 'scale' ? s[c.node]! : (w[c.node] = w[c.node]!.length === c.components ? w[c.node]! : new Float64Array(c.components));
      sampleChannel(c, seconds, target);
      local[c.node] = IDENTITY;  // marks it animated
    }
    const locals = this.scene.nodes.map((n, i) => (local[i] && !n.matrix ? composeTrs(t[i]!, r[i]!, s[i]!) : this.restLocal(n)));
    const world = this.worldMatrices(locals);
    const pose: GltfPose = { worldFromModel: [], positions: [], normals: [], tangents: [] };
    for (const p of this.scene.primitives) {
      const weights = w[p.node] ?? new Float64Array(0);
      const morphed = p.targetPositions.length > 0 && weights.some((x) => x !== 0);
      if (p.skin < 0 && !morphed) {
        pose.worldFromModel.push(world[p.node] ?? new Float32Array(p.worldFromModel));
        pose.positions.push(null);
        pose.normals.push(null);
        pose.tangents.push(null);
        continue;
      }
      const positions = Float32Array.from(p.positions);
      const normals = Float32Array.from(p.normals);
      if (morphed) morph(p, weights, positions, normals);
      if (p.skin >= 0) {
        const tangents = Float32Array.from(p.tangents);
        this.skin(p, world, positions, normals, tangents);
        pose.worldFromModel.push(IDENTITY);
        pose.tangents.push(tangents);
      } else {
        pose.worldFromModel.push(world[p.node] ?? new Float32Array(p.worldFromModel));
        pose.tangents.push(null);
      }
      pose.positions.push(positions);
      pose.normals.push(normals);
    }
    return pose;
  }

  private restLocal(n: GltfSceneData['nodes'][number]): Mat4 {
    return n.matrix ? new Float32Array(n.matrix) : composeTrs(n.translation, n.rotation, n.scale);
  }

  private worldMatrices(locals: Mat4[]): Mat4[] {
    const world: Array<Mat4 | undefined> = [];
    const visit = (i: number): Mat4 => {
      const done = world[i];
      if (done) return done;
      const parent = this.scene.nodes[i]!.parent;
      const m = parent >= 0 ? multiply(visit(parent), locals[i]!) : locals[i]!;
      world[i] = m;
      return m;
    };
    return locals.map((_, i) => visit(i));
  }

  // Linear blend skinning (3.7.3.3): v' = sum_k w_k jointWorld_k inverseBind_k v, in scene space.
  private skin(p: GltfPrimitiveData, world: Mat4[], positions: Float32Array, normals: Float32Array, tangents: Float32Array): void {
    const skin = this.scene.skins[p.skin]!;
    const joint = skin.joints.map((node, j) => multiply(world[node]!, skin.inverseBindMatrices.subarray(16 * j, 16 * j + 16)));
    const n = positions.length / 3;
    const m = new Float64Array(16);
    for (let v = 0; v < n; v++) {
      m.fill(0);
      let total = 0;
      for (let k = 0; k < 4; k++) total += p.weights[4 * v + k]!;
      for (let k = 0; k < 4; k++) {
        const wk = total > 0 ? p.weights[4 * v + k]! / total : k === 0 ? 1 : 0;
        if (wk === 0) continue;
        const jm = joint[p.joints[4 * v + k]!]!;
        for (let e = 0; e < 16; e++) m[e] = m[e]! + wk * jm[e]!;
      }
      transformPoint(m, positions, 3 * v);
      transformVector(m, normals, 3 * v, true);
      transformVector(m, tangents, 4 * v, true);
    }
  }
}

function morph(p: GltfPrimitiveData, weights: Float64Array, positions: Float32Array, normals: Float32Array): void {
  for (let t = 0; t < p.targetPositions.length; t++) {
    const wt = weights[t] ?? 0;
    if (wt === 0) continue;
    const dp = p.targetPositions[t]!;
    for (let i = 0; i < positions.length; i++) positions[i] = positions[i]! + wt * dp[i]!;
    const dn = p.targetNormals[t]!;
    if (dn.length === normals.length) for (let i = 0; i < normals.length; i++) normals[i] = normals[i]! + wt * dn[i]!;
  }
  for (let i = 0; i + 2 < normals.length; i += 3) {
    const len = Math.hypot(normals[i]!, normals[i + 1]!, normals[i + 2]!) || 1;
    for (let k = 0; k < 3; k++) normals[i + k] = normals[i + k]! / len;
  }
}

function transformPoint(m: Float64Array, a: Float32Array, i: number): void {
  const x = a[i]!, y = a[i + 1]!, z = a[i + 2]!;
  a[i] = m[0]! * x + m[4]! * y + m[8]! * z + m[12]!;
  a[i + 1] = m[1]! * x + m[5]! * y + m[9]! * z + m[13]!;
  a[i + 2] = m[2]! * x + m[6]! * y + m[10]! * z + m[14]!;
}

// Directions through the skinning matrix's upper 3x3 (as three.js skins normals), normalised.
function transformVector(m: Float64Array, a: Float32Array, i: number, normalise: boolean): void {
  if (i + 2 >= a.length) return;
  const x = a[i]!, y = a[i + 1]!, z = a[i + 2]!;
  let ox = m[0]! * x + m[4]! * y + m[8]! * z;
  let oy = m[1]! * x + m[5]! * y + m[9]! * z;
  let oz = m[2]! * x + m[6]! * y + m[10]! * z;
  if (normalise) {
    const len = Math.hypot(ox, oy, oz) || 1;
    ox /= len;
    oy /= len;
    oz /= len;
  }
  a[i] = ox;
  a[i + 1] = oy;
  a[i + 2] = oz;
}
