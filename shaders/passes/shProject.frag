#version 300 es
// SH9 projection of a radiance cube map (Ramamoorthi and Hanrahan 2001): fragment
// (k, face) of a 9 x 6 RGBA32F target gets face's share of
//   L_k = sum over texels of L(w) Y_k(w) dOmega(w)
// over mip uLevel of the source (face size uFaceSize), and in alpha that face's sum of
// dOmega; the consumer adds the six rows and rescales by 4 pi / (sum of dOmega).
// dOmega is the differential form (2/N)^2 / (1 + s^2 + t^2)^(3/2) at the texel centre:
// the exact atan form (cubeFace.glsl) evaluated inside these loops gave asymmetric
// weights on SwiftShader (band-1 sums of a constant map were not zero); the rescale
// makes the total exact, so a constant map still projects exactly.
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "sh9.glsl"

uniform samplerCube uSource;
uniform int uLevel;
uniform int uFaceSize;

out vec4 outCoefficient;

void main() {
  int k = int(gl_FragCoord.x);
  int face = int(gl_FragCoord.y);
  float n = float(uFaceSize);
  float texelArea = (2.0 / n) * (2.0 / n);
  vec3 sum = vec3(0.0);
  float omegaSum = 0.0;
  for (int j = 0; j < uFaceSize; j++) {
    for (int i = 0; i < uFaceSize; i++) {
      vec2 st = (vec2(float(i), float(j)) + 0.5) * (2.0 / n) - 1.0;
      vec3 raw = cubeFaceDirection(face, st.x, st.y);
      float r2 = dot(raw, raw);
      float omega = texelArea / (r2 * sqrt(r2));
      vec3 d = raw * inversesqrt(r2);
      sum += textureLod(uSource, d, float(uLevel)).rgb * sh9Component(k, d) * omega;
      omegaSum += omega;
    }
  }
  outCoefficient = vec4(sum, omegaSum);
}
