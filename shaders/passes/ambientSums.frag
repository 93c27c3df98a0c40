#version 300 es
// Per face, the solid-angle- and coverage-weighted sum of captured radiance and the
// sum of weights, into texel (face, 0) of a 6 x 1 RGBA32F target: the ambient
// estimate is their ratio over all faces (computed on the GPU, no readback stall).
// mode 0: HDR accumulation (RGB / A, coverage = falloff sum); mode 1: SDR (RGB, coverage = A).
precision highp float;
precision highp int;
precision highp sampler2DArray;

#include "cubeFace.glsl"

uniform sampler2DArray uAccumulation;
uniform sampler2DArray uFalloff;
uniform int uMode;
uniform int uFaceSize;
uniform float uMinWeight;
uniform int uPerChannel;          // 1: divide each channel by its own sum of w t^2
uniform float uCoverageGain;      // coverage = clamp(gain * summed falloff, 0, 1)

out vec4 outSums;

void main() {
  int face = int(gl_FragCoord.x);
  float n = float(uFaceSize);
  vec3 sum = vec3(0.0);
  float weight = 0.0;
  for (int j = 0; j < uFaceSize; j++) {
    for (int i = 0; i < uFaceSize; i++) {
      vec4 a = texelFetch(uAccumulation, ivec3(i, j, face), 0);
      vec3 radiance;
      float coverage;
      if (uMode == 0) {
        if (a.a <= uMinWeight) continue;
        vec4 fw = texelFetch(uFalloff, ivec3(i, j, face), 0);
        radiance = uPerChannel != 0 ? a.rgb / max(fw.gba, vec3(uMinWeight)) : a.rgb / a.a;
        coverage = clamp(uCoverageGain * fw.r, 0.0, 1.0);
      } else {
        if (a.a <= 0.0) continue;
        radiance = a.rgb;
        coverage = 1.0;
      }
      vec2 st0 = vec2(float(i), float(j)) * (2.0 / n) - 1.0;
      float w = texelSolidAngle(st0, st0 + 2.0 / n) * coverage;
      sum += radiance * w;
      weight += w;
    }
  }
  outSums = vec4(sum, weight);
}
