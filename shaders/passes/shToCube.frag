#version 300 es
// A radiance cube map from 9 SH radiance coefficients (the platform's light estimate,
// WebXR XRLightEstimate.sphericalHarmonicsCoefficients): L(d) = sum_k c_k Y_k(d) at each
// texel's direction, clamped at 0 (a truncated SH series rings below zero).
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "sh9.glsl"

uniform vec3 uCoefficients[9];
uniform int uFace;
uniform float uFaceSize;

out vec4 outRadiance;

void main() {
  vec3 d = faceTexelDirection(uFace, uFaceSize);
  float y[9];
  sh9Basis(d, y);
  vec3 L = vec3(0.0);
  for (int k = 0; k < 9; k++) L += uCoefficients[k] * y[k];
  outRadiance = vec4(max(L, vec3(0.0)), 1.0);
}
