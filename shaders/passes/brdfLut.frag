#version 300 es
// Split-sum BRDF lookup (Karis 2013): for NoV (x) and perceptual roughness (y),
// scale A and bias B with  integral of the specular BRDF x (n.l) = F0 A + B,  estimated
// with uSampleCount GGX-importance-sampled Hammersley points (web/src/ibl/brdfLut.ts is
// the CPU reference with the same points).
precision highp float;
precision highp int;

#include "ggx.glsl"

uniform vec2 uSize;
uniform int uSampleCount;

out vec4 outScaleBias;

void main() {
  vec2 uv = gl_FragCoord.xy / uSize;
  float NoV = max(uv.x, 1e-4);
  float alpha = uv.y * uv.y;
  vec3 V = vec3(sqrt(1.0 - NoV * NoV), 0.0, NoV);
  vec3 N = vec3(0.0, 0.0, 1.0);
  float a = 0.0;
  float b = 0.0;
  uint count = uint(uSampleCount);
  for (uint i = 0u; i < count; i++) {
    vec3 H = importanceSampleGgx(hammersley(i, count), N, alpha);
    vec3 L = 2.0 * dot(V, H) * H - V;
    float NoL = max(L.z, 0.0);
    float NoH = max(H.z, 0.0);
    float VoH = max(dot(V, H), 0.0);
    if (NoL > 0.0) {
      float gVis = smithGgxIbl(NoV, NoL, alpha) * VoH / (NoH * NoV);
      float fc = pow(1.0 - VoH, 5.0);
      a += (1.0 - fc) * gVis;
      b += fc * gVis;
    }
  }
  outScaleBias = vec4(a / float(count), b / float(count), 0.0, 1.0);
}
