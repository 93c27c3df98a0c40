#version 300 es
// Compact sources, step 3 of 3: the residual radiance the prefilter reads, level 0: a
// texel of a tile that became a light keeps only the threshold's luminance (its hue kept),
// every other texel its value (coverage in alpha as it was). The lights hold the rest.
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "ggx.glsl"
#include "compactSources.glsl"

uniform samplerCube uRadiance;
uniform highp sampler2D uSources;
uniform int uFace;
uniform int uSize;
uniform float uTopLod;

out vec4 outColor;

void main() {
  vec4 c = textureLod(uRadiance, faceTexelDirection(uFace, float(uSize)), 0.0);
  float lum = dot(LUMINANCE_WEIGHTS, c.rgb);
  float threshold = compactSourceThreshold(uRadiance, uTopLod);
  if (lum > threshold) {
    ivec2 p = ivec2(gl_FragCoord.xy);
    int tile = compactSourceTile(uFace, p.x, p.y, uSize);
    for (int k = 0; k < COMPACT_SOURCE_COUNT; k++) {
      float index = texelFetch(uSources, ivec2(k, 0), 0).a;
      if (index < 0.0) break;
      if (int(index) == tile) {
        c.rgb *= threshold / lum;
        break;
      }
    }
  }
  outColor = c;
}
