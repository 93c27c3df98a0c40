#version 300 es
// Compact sources, step 1 of 3 (web/src/common/compactSources.ts): every tile's excess over
// the threshold, summed over its texels (level 0, read with a nearest sampler so each
// texel is its own value). Output (2 x 6 x TILES) x TILES, two texels per tile: even x:
// (power RGB = sum of excess x dOmega, weight = sum of luminance excess x dOmega); odd x:
// (sum of weight x direction, 0), whose length over the weight gives the spread.
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "ggx.glsl"
#include "compactSources.glsl"

uniform samplerCube uRadiance;
uniform int uSize;      // level 0's face size
uniform float uTopLod;  // its 1-px mip

out vec4 outColor;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  int cell = p.x / 2;
  int face = cell / COMPACT_SOURCE_TILES;
  int tx = cell % COMPACT_SOURCE_TILES;
  int ts = uSize / COMPACT_SOURCE_TILES;
  float n = float(uSize);
  float threshold = compactSourceThreshold(uRadiance, uTopLod);
  vec4 sum = vec4(0.0);
  for (int j = p.y * ts; j < (p.y + 1) * ts; j++) {
    for (int i = tx * ts; i < (tx + 1) * ts; i++) {
      vec2 st = (vec2(float(i), float(j)) + 0.5) * (2.0 / n) - 1.0;
      vec3 d = cubeFaceDirection(face, st.x, st.y);
      float len2 = dot(d, d);
      vec3 L = d * inversesqrt(len2);
      vec3 c = textureLod(uRadiance, L, 0.0).rgb;
      float lum = dot(LUMINANCE_WEIGHTS, c);
      if (lum <= threshold) continue;
      float dOmega = (4.0 / (n * n)) / (len2 * sqrt(len2));
      float w = (lum - threshold) * dOmega;
      if (p.x % 2 == 0) sum += vec4(c * (1.0 - threshold / lum) * dOmega, w);
      else sum.xyz += L * w;
    }
  }
  outColor = sum;
}
