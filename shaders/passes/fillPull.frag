#version 300 es
// The hole fill's pull (Gortler et al. 1996, "The Lumigraph", 3.4: pull-push): one level
// of the pyramid from the level below, per face (a texel's four children lie in its own
// face, so no seam is crossed). The pyramid carries the ratio data / prior, so the push
// keeps the prior's up/down shape where it extrapolates. Per texel:
//   ratio = sum(omega a ratio) / sum(omega a),  a = min(1, 4 sum(omega a) / sum(omega))
// (omega the children's solid angles): one fully covered child makes its parent fully
// confident, as in Gortler's clamped weights.
// uFromData 1: children from the data layer (radiance and coverage; ratio computed
// here), 0: from the pyramid level below.
precision highp float;
precision highp int;
precision highp sampler2DArray;

#include "cubeFace.glsl"
#include "fillPrior.glsl"

uniform sampler2DArray uChildren;
uniform int uFromData;
uniform int uFace;
uniform float uChildSize;     // children per face side (2 x this level's size)

out vec4 outPulled;

void main() {
  ivec2 parent = ivec2(gl_FragCoord.xy);
  vec3 sum = vec3(0.0);
  float wa = 0.0, w = 0.0;
  float childStep = 2.0 / uChildSize;
  for (int dj = 0; dj < 2; dj++) {
    for (int di = 0; di < 2; di++) {
      ivec2 c = parent * 2 + ivec2(di, dj);
      vec4 v = texelFetch(uChildren, ivec3(c, uFace), 0);
      vec2 st0 = vec2(c) * childStep - 1.0;
      float omega = texelSolidAngle(st0, st0 + childStep);
      vec3 ratio = v.rgb;
      if (uFromData != 0 && v.a > 0.0) ratio = priorRatio(v.rgb, priorRadiance(cubeFaceDirection(uFace, st0.x + 0.5 * childStep, st0.y + 0.5 * childStep)));
      sum += omega * v.a * ratio;
      wa += omega * v.a;
      w += omega;
    }
  }
  outPulled = vec4(wa > 0.0 ? sum / wa : vec3(0.0), min(1.0, 4.0 * wa / w));
}
