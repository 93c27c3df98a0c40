#version 300 es
// Compact sources, step 2 of 3: the COMPACT_SOURCE_COUNT brightest compact tiles, sorted,
// as lights (the layout of compactSources.glsl). A tile is compact when the rms angle of
// its excess about the centroid, sqrt(2 (1 - |sum w l| / sum w)) for small angles, is at
// most COMPACT_SOURCE_MAX_SPREAD_TEXELS texels. Column k finds the tile of rank k (ties by
// index), so the list needs no readback and no sort on the CPU. The spread stored is the
// shading spread (common/compactSources.ts, shadingSpread): the centres' plus the bilinear
// read's footprint.
precision highp float;
precision highp int;

uniform highp sampler2D uTiles;  // compactSourceTiles.frag's output
uniform float uMaxSpread;        // radians
uniform float uTexelAngle;       // radians: a texel's width at a face's centre, 2 / size

out vec4 outColor;

const int kRowTiles = 6 * COMPACT_SOURCE_TILES;
const int kTileCount = kRowTiles * COMPACT_SOURCE_TILES;

vec4 powerOf(int t) { return texelFetch(uTiles, ivec2(2 * (t % kRowTiles), t / kRowTiles), 0); }
vec4 momentOf(int t) { return texelFetch(uTiles, ivec2(2 * (t % kRowTiles) + 1, t / kRowTiles), 0); }

float spreadOf(int t, float w) {
  float ml = length(momentOf(t).xyz) / w;
  return sqrt(max(0.0, 2.0 * (1.0 - ml)));
}

float scoreOf(int t) {
  float w = powerOf(t).a;
  if (!(w > 0.0)) return 0.0;
  return spreadOf(t, w) <= uMaxSpread ? w : 0.0;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  outColor = p.y == 0 ? vec4(0.0, 0.0, 0.0, -1.0) : vec4(0.0);
  for (int t = 0; t < kTileCount; t++) {
    float s = scoreOf(t);
    if (s <= 0.0) continue;
    int rank = 0;
    for (int u = 0; u < kTileCount; u++) {
      float su = scoreOf(u);
      if (su > s || (su == s && u < t)) rank++;
    }
    if (rank != p.x) continue;
    vec4 power = powerOf(t);
    if (p.y == 0) outColor = vec4(power.rgb, float(t));
    else {
      vec3 dir = normalize(momentOf(t).xyz);
      float spread = spreadOf(t, power.a);
      float ma = max(abs(dir.x), max(abs(dir.y), abs(dir.z)));
      outColor = vec4(dir, sqrt(spread * spread + uTexelAngle * uTexelAngle * ma * ma * ma / 3.0));
    }
    return;
  }
}
