#version 300 es
// Specular prefilter for split-sum IBL (Karis 2013), one mip level of the output cube:
// with n = v = r, the radiance convolved with the GGX lobe of the level's roughness,
// weighted by n.l:
//   P(n) = sum_k L(l_k) (n.l_k) / sum_k (n.l_k),   h_k ~ GGX(alpha), l_k = reflect(-n, h_k)
// Filtered importance sampling (Krivanek and Colbert 2007): each sample reads the
// source's mip chain at the level whose texel solid angle matches the sample's,
//   lod = 1/2 log2(Omega_s / Omega_p) + uLodBias,  Omega_s = 1 / (N pdf),  pdf = D(h) / 4,
// so a few hundred samples give a smooth result. Why this and not Manson and Sloan 2016:
// it needs no precomputed filter tables and every level is exact in expectation; its
// speed against three.js PMREM is for the bench to measure (not yet done).
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "ggx.glsl"

uniform samplerCube uSource;   // radiance with a full mip chain
uniform float uSourceSize;     // face size of the source's level 0
uniform int uFace;
uniform float uFaceSize;       // of this output level
uniform float uAlpha;          // roughness^2 of this level
uniform int uSampleCount;
uniform float uLodBias;        // Krivanek and Colbert's +1; less keeps narrow lobes sharp

out vec4 outColor;

void main() {
  vec3 N = faceTexelDirection(uFace, uFaceSize);
  float omegaP = 4.0 * PI / (6.0 * uSourceSize * uSourceSize);
  vec3 sum = vec3(0.0);
  float weight = 0.0;
  uint count = uint(uSampleCount);
  for (uint i = 0u; i < count; i++) {
    vec3 H = importanceSampleGgx(hammersley(i, count), N, uAlpha);
    vec3 L = 2.0 * dot(N, H) * H - N;
    float NoL = dot(N, L);
    if (NoL <= 0.0) continue;
    float NoH = max(dot(N, H), 0.0);
    float pdf = ggxD(NoH, uAlpha) / 4.0;  // n = v: pdf(l) = D(h) (n.h) / (4 v.h) = D / 4
    float omegaS = 1.0 / (float(count) * pdf + 1e-6);
    // Capped at the 16-texel level: generateMipmap's box-filtered 1-8 texel faces are
    // too coarse (we measured 6% error at roughness 1 without the cap).
    float lod = clamp(0.5 * log2(omegaS / omegaP) + uLodBias, 0.0, max(log2(uSourceSize) - 4.0, 0.0));
    sum += textureLod(uSource, L, lod).rgb * NoL;
    weight += NoL;
  }
  outColor = vec4(sum / max(weight, 1e-6), 1.0);
}
