// Compact bright sources (a sun, a bare lamp) taken out of the radiance before the GGX
// prefilter and added back at shading, at the exact roughness, as small lights. Why: a
// sun holds 65% of rooitou_park's energy in 19 of 98304 texels; a prefiltered level mixes
// two stored lobes to make the one in between, and with a point-like source that mix IS
// the highlight's shape (35% off brute force at r = 0.1, 15% at 0.3-0.5: e2e/ibl.spec.ts).
// The residual is as smooth as a sunless sky, where the same mix is within 1-3%.
// One definition for TypeScript and GLSL (injected by gpu/shaderConstants.ts).

/** Lights kept per probe (the brightest compact tiles); each costs shading a few ALU ops. */
export const COMPACT_SOURCE_COUNT = 8;

/** The cube's faces are cut into TILES x TILES tiles; each tile's excess is one candidate light. */
export const COMPACT_SOURCE_TILES = 8;

/**
 * A texel is a source where its luminance exceeds this multiple of the cube's mean
 * (the excess over it goes to the light). Sunless panoramas peak at 20x (lebombo) and
 * 52x (kiara_1_dawn): untouched. rooitou_park's sun is 42630x, venice_sunset's 1653x.
 */
export const COMPACT_SOURCE_THRESHOLD_OVER_MEAN = 64;

/**
 * A tile's excess is taken out only if its rms angular spread about its centroid is at
 * most this many texels of the cube (a sun: 0.4-0.6). A softbox or a window (studio_small_03:
 * 2.7 texels) stays in the residual: one widened lobe cannot draw its shape (it was 19%
 * off at r = 0.1 as a light, against 6-10% prefiltered).
 */
export const COMPACT_SOURCE_MAX_SPREAD_TEXELS = 1.5;

/**
 * A light's spread as shading uses it: the rms angle of its excess about the centroid
 * over texel centres, plus the footprint of the bilinear read every shading path sees
 * (a tent of one texel per axis: variance texel^2 / 6 per axis, a third of a texel's
 * solid angle in all): sigma^2 = sigma_centres^2 + Omega_texel / 3. On rooitou_park's sun
 * 0.53 degrees against 0.38 over the centres.
 *
 * A light with spread sigma under a lobe wider than itself (alpha^2 >= LIMIT sigma^2) is
 * shaded as one GGX lobe widened to alpha'^2 = alpha^2 + k sigma^2, k = 1/4: within 0.5%
 * there. Under a narrower lobe, widening puts alpha'^2 / alpha^2 times too much light in
 * the lobe's tail (GGX falls as alpha^2 / theta^4): 2.7x at 2 degrees from rooitou's sun
 * at r = 0.05, which is that scene's whole error. There the light is five points, the
 * sigma points of its footprint (Julier and Uhlmann's unscented transform in two
 * dimensions, kappa = 1: the centre with weight 1/3, four at +-sqrt(3) s along two
 * tangent axes, s^2 = sigma^2 / 2 per axis, 1/6 each), which keep its mean and covariance
 * and so its far field to second order. Each point's lobe is widened by s^2 / 4 so the
 * five merge, with the asked-for GGX tail kept and the widening's extra energy in a core
 * that falls as theta^-6 (compactSources.glsl, compactSourcePoint). On a CPU model with
 * the residual prefiltered exactly, at the 1536 test directions: rooitou_park r = 0.05
 * 3.9% (one widened lobe: 50%), r = 0.1 0.4% (4.9%), venice_sunset 1.2% and 0.3%;
 * within 6 degrees of rooitou's sun r = 0.05 19% (62%), r = 0.1 2.6% (18%), the rest
 * the five points' shape inside the sun's own half-degree.
 */
export const COMPACT_SOURCE_SPREAD_WIDENING = 0.25;
export const COMPACT_SOURCE_SIGMA_POINT_LIMIT = 16;
/** Each sigma point's lobe: alpha'^2 = alpha^2 + this x sigma^2 (s^2 / 4, s^2 = sigma^2 / 2 per axis). */
export const COMPACT_SOURCE_POINT_WIDENING = 0.125;

/** A light's shading spread (radians) from its spread over texel centres and its direction, on a cube of face `size`. */
export function shadingSpread(centreSpread: number, direction: readonly number[], size: number): number {
  const ma = Math.max(Math.abs(direction[0]!), Math.abs(direction[1]!), Math.abs(direction[2]!));
  const texelSolidAngle = (2 / size) ** 2 * ma ** 3; // (2/N)^2 / (1 + s^2 + t^2)^(3/2)
  return Math.sqrt(centreSpread * centreSpread + texelSolidAngle / 3);
}

/**
 * The GGX lobe's normalisation with n = v, W(alpha) = integral over l of D(h) (n.l) dl,
 * in closed form (u = cos^2 theta_h, b = 1 - alpha^2):
 *   W = 4 / b^2 [ (1 + a2) + a2 (2 ln a2 - 2 - 2 ln((1 + a2) / 2)) ],  a2 = alpha^2,
 * 4 at alpha -> 0 and 1 at alpha = 1. The prefilter divides by the same sum, so a light of
 * power P adds P D(h) (n.l) / W to the prefiltered radiance.
 */
export function lobeNormalisation(alpha: number): number {
  const a2 = Math.max(alpha * alpha, 1e-12);
  if (a2 > 0.999) return 1;
  const b = 1 - a2;
  return (4 / (b * b)) * (1 + a2 + a2 * (2 * Math.log(a2) - 2 - 2 * Math.log((1 + a2) / 2)));
}

/** W at perceptual roughness i / (samples - 1), i.e. alpha = r^2 (linear between samples in shading). */
export const LOBE_NORMALISATION_SAMPLES = 65;
export const LOBE_NORMALISATION_TABLE: readonly number[] = Array.from({ length: LOBE_NORMALISATION_SAMPLES }, (_, i) => lobeNormalisation((i / (LOBE_NORMALISATION_SAMPLES - 1)) ** 2));
