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

// The sources' share of split-sum prefiltered light in direction R at a perceptual
// roughness: what the prefilter (n = v = R) would have made of them, P D(h) (R.l) / W,
// with the lobe widened by each light's spread. `lights` is a probe's sources as shading
// gets them (a uniform block filled on the GPU): lights[k] the first row's column k,
// lights[COMPACT_SOURCE_COUNT + k] the second's.
vec3 compactSourcesSpecular(vec4 lights[2 * COMPACT_SOURCE_COUNT], vec3 R, float perceptualRoughness) {
  float r = clamp(perceptualRoughness, 0.0, 1.0);
  float alpha = r * r;
  vec3 sum = vec3(0.0);
  for (int k = 0; k < COMPACT_SOURCE_COUNT; k++) {
    vec4 power = lights[k];
    if (power.a < 0.0) break;
    vec4 shape = lights[COMPACT_SOURCE_COUNT + k];
    float NoL = dot(R, shape.xyz);
    if (NoL <= 0.0) continue;
    float a = max(sqrt(alpha * alpha + COMPACT_SOURCE_SPREAD_WIDENING * shape.w * shape.w), 1e-3);
    // 1 - (n.h)^2 = |R - l|^2 / 4 with h halfway: exact where R.l is within float
    // precision of 1 (a sharp lobe on the light).
    vec3 diff = R - shape.xyz;
    float q = 0.25 * dot(diff, diff);
    float a2 = a * a;
    float d = (1.0 - q) * a2 + q;
    sum += power.rgb * (a2 / (PI * d * d)) * NoL / lobeNormalisation(a);
  }
  return sum;
}

