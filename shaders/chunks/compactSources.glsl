// Compact bright sources (web/src/common/compactSources.ts): where they are found, and how
// shading adds them back. Needs ggx.glsl and cubeFace.glsl included before it.
//
// A probe's sources are a COMPACT_SOURCE_COUNT x 2 RGBA32F texture, copied on the GPU into
// a uniform buffer for shading: column k, first row: the light's power (radiance x sr,
// RGB) and its tile's index (-1: no light; lights are sorted brightest first); second row:
// its unit direction and rms angular spread (radians).

// The luminance above which a texel's excess is a source's: a multiple of the cube's mean,
// the mean of the six texels of its 1-px mip (the mips integrate by solid angle).
float compactSourceThreshold(samplerCube radiance, float topLod) {
  float sum = 0.0;
  for (int f = 0; f < 6; f++) sum += dot(LUMINANCE_WEIGHTS, textureLod(radiance, kCubeFaceMajor[f], topLod).rgb);
  return COMPACT_SOURCE_THRESHOLD_OVER_MEAN * sum / 6.0;
}

// Index of the tile holding texel (i, j) of face `face` of an n-texel face: rows of
// 6 x TILES tiles (face-major within a row), TILES rows.
int compactSourceTile(int face, int i, int j, int n) {
  int ts = n / COMPACT_SOURCE_TILES;
  return (j / ts) * (6 * COMPACT_SOURCE_TILES) + face * COMPACT_SOURCE_TILES + i / ts;
}

const float kLobeNormalisation[LOBE_NORMALISATION_SAMPLES] = LOBE_NORMALISATION_TABLE;

// W(alpha), the GGX lobe's normalisation with n = v (the prefilter's sum of weights).
float lobeNormalisation(float alpha) {
  float x = clamp(sqrt(alpha), 0.0, 1.0) * float(LOBE_NORMALISATION_SAMPLES - 1);
  int i = min(int(floor(x)), LOBE_NORMALISATION_SAMPLES - 2);
  return mix(kLobeNormalisation[i], kLobeNormalisation[i + 1], x - float(i));
}

// A point of power P at direction l through the prefilter's lobe (n = v = R) of roughness
// alpha widened to a (a >= alpha): P D'(h) (R.l) / W(a), D' = [alpha^2 / d^2 + 2 a^2
// (a^2 - alpha^2) / d^3] / pi with d = (1 - q) a^2 + q, q = sin^2 theta_h. With a = alpha
// it is the GGX lobe; wider, it keeps the GGX tail alpha^2 / theta_h^4 of the lobe asked
// for and puts the rest in a core of width a that falls as theta_h^-6 (energy 1 either
// way in the small-angle limit, so W(a) stands for its normalisation).
vec3 compactSourcePoint(vec3 power, vec3 R, vec3 l, float alpha, float a) {
  float NoL = dot(R, l);
  if (NoL <= 0.0) return vec3(0.0);
  // 1 - (n.h)^2 = |R - l|^2 / 4 with h halfway: exact where R.l is within float
  // precision of 1 (a sharp lobe on the light).
  vec3 diff = R - l;
  float q = 0.25 * dot(diff, diff);
  float a2 = a * a;
  float d = (1.0 - q) * a2 + q;
  float D = (alpha * alpha / (d * d) + 2.0 * a2 * (a2 - alpha * alpha) / (d * d * d)) / PI;
  return power * D * NoL / lobeNormalisation(a);
}

// The sources' share of split-sum prefiltered light in direction R at a perceptual
// roughness: what the prefilter (n = v = R) would have made of them (compactSources.ts,
// COMPACT_SOURCE_SPREAD_WIDENING): under a lobe wider than the light, one GGX lobe
// widened by its spread; under a narrower one, its five sigma points, each a lobe
// widened by an eighth of the spread's variance with the asked-for tail. `lights` is a
// probe's sources as shading gets them (a uniform block filled on the GPU): lights[k]
// the first row's column k, lights[COMPACT_SOURCE_COUNT + k] the second's.
vec3 compactSourcesSpecular(vec4 lights[2 * COMPACT_SOURCE_COUNT], vec3 R, float perceptualRoughness) {
  float r = clamp(perceptualRoughness, 0.0, 1.0);
  float alpha = max(r * r, 1e-3);
  vec3 sum = vec3(0.0);
  for (int k = 0; k < COMPACT_SOURCE_COUNT; k++) {
    vec4 power = lights[k];
    if (power.a < 0.0) break;
    vec4 shape = lights[COMPACT_SOURCE_COUNT + k];
    vec3 l = shape.xyz;
    float s2 = shape.w * shape.w;
    if (alpha * alpha >= COMPACT_SOURCE_SIGMA_POINT_LIMIT * s2) {
      float a = sqrt(alpha * alpha + COMPACT_SOURCE_SPREAD_WIDENING * s2);
      sum += compactSourcePoint(power.rgb, R, l, a, a);
      continue;
    }
    if (dot(R, l) <= -0.5) continue; // every point is behind: nothing from this light
    vec3 t1 = normalize(cross(l, abs(l.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0)));
    vec3 t2 = cross(l, t1);
    float offset = sqrt(1.5 * s2); // sqrt(3) s, s^2 = sigma^2 / 2 per axis
    float a = sqrt(alpha * alpha + COMPACT_SOURCE_POINT_WIDENING * s2);
    vec3 c = compactSourcePoint(power.rgb, R, l, alpha, a) / 3.0;
    c += (compactSourcePoint(power.rgb, R, normalize(l + offset * t1), alpha, a) + compactSourcePoint(power.rgb, R, normalize(l - offset * t1), alpha, a) +
          compactSourcePoint(power.rgb, R, normalize(l + offset * t2), alpha, a) + compactSourcePoint(power.rgb, R, normalize(l - offset * t2), alpha, a)) / 6.0;
    sum += c;
  }
  return sum;
}

// The sources' share of irradiance / pi at normal n: their term at roughness 1 (with n =
// v, GGX at alpha = 1 weighted by n.l is the cosine lobe). Shading adds it to the
// irradiance cube, which holds the residual's (irradianceConvolve.frag).
vec3 compactSourcesIrradianceOverPi(vec4 lights[2 * COMPACT_SOURCE_COUNT], vec3 n) {
  return compactSourcesSpecular(lights, n, 1.0);
}
