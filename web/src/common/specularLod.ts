// Perceptual roughness <-> where the prefiltered specular light is stored, one mapping for
// the prefilter (which roughness each level holds), shading (where a material reads;
// shaders/chunks/specularRead.glsl, checked against this in e2e/constants.spec.ts), the
// tests' reference roughness, the bench and the eval.
//
// The roughness nodes are spaced uniformly in m = r (2 - r) (Filament's
// perceptualRoughnessToLod, also the r (2 - r) of three.js's roughnessToMip at low
// roughness), dense where the GGX lobe narrows fast. Node 0 (the mirror, r = 0) is the
// radiance cube itself, at full resolution; node k >= 1 is mip k - 1 of the specular
// cube. So the first blurred lobe is stored at the cube's full size, not at half of it:
// with 6 specular levels the nodes are r = 0, 0.087, 0.184, 0.29, 0.42, 0.59, 0.76, 1 at
// 128, 128, 64, 32, 16, 8 and 4 px for a 128-px cube, and the irradiance cube (16 px).
// (The first version kept the mirror as mip 0 and spaced levels linearly, r = 0, 0.2, ..:
// r = 0.1 then read halfway between a mirror and a lobe stored at half resolution.)
//
// The last node, r = 1, is the irradiance / pi cube: with n = v, GGX at alpha = 1 is
// uniform in h, so its lobe weighted by n.l is the cosine lobe. The last mip holds the
// lobe halfway (in spread) between the node before and r = 1, 0.76 with 6 levels. With the
// last mip at r = 1, shading read r = 0.8 as a mix of r = 0.59 and 1 and erred 3.2% on
// kiara (e2e/ibl.spec.ts, bound 3%); the extra node puts a CPU model of the same mix
// under 1.2% at r = 0.65-0.95.

/**
 * Position u at which shading reads perceptual roughness r, in [-1, levels]: u in [0,
 * levels - 1] is a (fractional) mip of the specular cube; u in [-1, 0) mixes the mirror (the
 * radiance cube) with mip 0 by u + 1; u in (levels - 1, levels] mixes the last mip with the
 * irradiance / pi cube by u - levels + 1.
 */
export function specularLod(r: number, levels: number): number {
  const c = Math.min(Math.max(r, 0), 1);
  const spread = lobeSpread(c);
  let k = Math.min(Math.floor(levels * c * (2 - c)), levels - 1);
  if (k === levels - 1 && spread >= nodeSpread(levels, levels)) k = levels;
  const v0 = nodeSpread(k, levels);
  const v1 = nodeSpread(k + 1, levels);
  return k + (spread - v0) / (v1 - v0) - 1;
}

/** Roughness of node k < levels (node 0: the mirror; node k: specular mip k - 1). */
function nodeRoughness(k: number, levels: number): number {
  return 1 - Math.sqrt(1 - Math.min(k / levels, 1));
}

/**
 * The lobe spread of node k of levels + 2: nodes below `levels` by nodeRoughness; node
 * `levels` (the last mip) halfway between the one before and r = 1; node levels + 1, r = 1
 * (the irradiance cube).
 */
function nodeSpread(k: number, levels: number): number {
  if (k < levels) return lobeSpread(nodeRoughness(k, levels));
  const one = lobeSpread(1);
  return k === levels ? 0.5 * (lobeSpread(nodeRoughness(levels - 1, levels)) + one) : one;
}

/**
 * Between two nodes, shading mixes their lobes; the mix whose angular spread (second
 * moment) matches the lobe wanted is the weight. The spread of the GGX lobe with n = v,
 * weighted by n.l, E[theta_l^2], against perceptual roughness: LOBE_SPREAD_TABLE[i] at r = i / 64
 * (computed once here, injected into the shaders as a constant: shaderConstants.ts).
 * Weights linear in m = r (2 - r) read r = 0.05 as 58% of a lobe twice as wide (5.5%
 * error on kiara, 71% on rooitou's sun); linear in alpha they fit the sharp end but
 * not the rough (7% at r = 0.8).
 */
export const LOBE_SPREAD_SAMPLES = 65;

function lobeSecondMoment(alpha: number): number {
  const a2 = Math.max(alpha * alpha, 1e-12);
  let num = 0;
  let den = 0;
  const n = 4096;
  for (let i = 0; i < n; i++) {
    const theta = ((i + 0.5) / n) * (Math.PI / 2); // angle of l from n; h halfway
    const c = Math.cos(theta / 2);
    const d = c * c * (a2 - 1) + 1;
    const w = (a2 / (Math.PI * d * d)) * Math.cos(theta) * Math.sin(theta);
    num += theta * theta * w;
    den += w;
  }
  return num / den;
}

export const LOBE_SPREAD_TABLE: readonly number[] = Array.from({ length: LOBE_SPREAD_SAMPLES }, (_, i) => (i === 0 ? 0 : lobeSecondMoment((i / (LOBE_SPREAD_SAMPLES - 1)) ** 2)));

/** The lobe's spread at perceptual roughness r, linear between the table's samples. */
export function lobeSpread(r: number): number {
  const x = Math.min(Math.max(r, 0), 1) * (LOBE_SPREAD_SAMPLES - 1);
  const i = Math.min(Math.floor(x), LOBE_SPREAD_SAMPLES - 2);
  return LOBE_SPREAD_TABLE[i]! + (x - i) * (LOBE_SPREAD_TABLE[i + 1]! - LOBE_SPREAD_TABLE[i]!);
}

/** Perceptual roughness whose lobe has spread v (the inverse of lobeSpread; bisection, to 1e-12). */
function roughnessOfSpread(v: number): number {
  let lo = 0;
  let hi = 1;
  for (let i = 0; i < 48; i++) {
    const mid = 0.5 * (lo + hi);
    if (lobeSpread(mid) < v) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

/** Perceptual roughness that mip `level` of a `levels`-mip specular cube is prefiltered at (the inverse of specularLod). */
export function levelRoughness(level: number, levels: number): number {
  const k = Math.min(Math.max(level + 1, 0), levels);
  return k < levels ? nodeRoughness(k, levels) : roughnessOfSpread(nodeSpread(levels, levels));
}
