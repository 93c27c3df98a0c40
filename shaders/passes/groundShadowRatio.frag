#version 300 es
// The floor's share of irradiance the object leaves, E_unblocked / E (luminance), over the
// floor square around the object (web/src/common/groundShadow.ts: Debevec 1998's
// differential rendering). E of an up-facing point: the residual sky in
// GROUND_SHADOW_DIRECTIONS cells of equal solid angle, L(cell) cos(theta) 2 pi / K each,
// plus each compact source, P cos(theta); each term visible or not by its shadow map
// (2 x 2 comparison filtering).
precision highp float;
precision highp sampler2DArrayShadow;
#include "shadowSpace.glsl"

uniform sampler2DArrayShadow uShadowMaps;
uniform samplerCube uResidual;      // ProbeLighting.mirror: the radiance less its sources
uniform float uResidualLod;         // its mip whose texels are about one cell
uniform vec4 uBoundingSphere;       // world centre, radius
uniform vec4 uFloor;                // world centre of the square (on the floor), half side
uniform float uFloorPx;
uniform float uDepthBias;           // in shadow-space depth units (0..1)
layout(std140) uniform CompactSources { vec4 uSources[2 * COMPACT_SOURCE_COUNT]; };

out vec4 outRatio;

float visible(vec3 p, vec3 l, int layer) {
  vec3 s = shadowSpace(p, l, uBoundingSphere.xyz, uBoundingSphere.w);
  if (abs(s.x) > 1.0 || abs(s.y) > 1.0) return 1.0;
  return texture(uShadowMaps, vec4(0.5 * s.xy + 0.5, float(layer), clamp(0.5 * s.z + 0.5 - uDepthBias, 0.0, 1.0)));
}

void main() {
  vec2 uv = gl_FragCoord.xy / uFloorPx;  // texel centres; u along +x, v along +z
  vec3 p = uFloor.xyz + vec3((2.0 * uv.x - 1.0) * uFloor.w, 0.0, (2.0 * uv.y - 1.0) * uFloor.w);
  float total = 0.0;
  float unblocked = 0.0;
  for (int k = 0; k < GROUND_SHADOW_DIRECTIONS + COMPACT_SOURCE_COUNT; k++) {
    vec4 l = shadowDirection(k, uSources);
    if (l.w == 0.0 || l.y <= 0.0) continue;
    float w = k < GROUND_SHADOW_DIRECTIONS
      ? dot(LUMINANCE_WEIGHTS, textureLod(uResidual, l.xyz, uResidualLod).rgb) * l.y * (6.283185307179586 / float(GROUND_SHADOW_DIRECTIONS))
      : dot(LUMINANCE_WEIGHTS, uSources[k - GROUND_SHADOW_DIRECTIONS].rgb) * l.y;
    total += w;
    unblocked += w * visible(p, l.xyz, k);
  }
  outRatio = vec4(total > 0.0 ? unblocked / total : 1.0);
}
