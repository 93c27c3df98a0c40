#version 300 es
// Specular prefilter for split-sum IBL (Karis 2013), one mip level of the output cube (mip
// l holds roughness levelRoughness(l), web/src/common/specularLod.ts; the mirror is the
// radiance cube itself):
// with n = v = r, the radiance convolved with the GGX lobe of the level's roughness,
// weighted by n.l:
//   P(n) = sum_k L(l_k) (n.l_k) / sum_k (n.l_k),   h_k ~ GGX(alpha), l_k = reflect(-n, h_k)
// Two ways, chosen per level (GgxPrefilterPass):
//  - sharp levels: filtered importance sampling (Krivanek and Colbert 2007): each sample
//    reads the source's mip chain at the level whose texel solid angle matches the
//    sample's, so a few hundred samples give a smooth result. The samples (l_k in the
//    tangent frame of n, and their source LOD) are the same for every texel of a level
//    and come from a table made once on the CPU (web/src/ibl/ggxSamples.ts).
//  - rough levels: every texel of a small mip of the source (uIntegrateSize texels a
//    face) weighted by the lobe, D(h) (n.l) dOmega: exact at that resolution, with none
//    of the sampling noise a tiny bright source (a sun, a softbox) gives wide lobes
//    (three.js PMREM does the same for its roughest levels).
// Why this and not Manson and Sloan 2016: no precomputed filter tables, every level exact
// in expectation or by integration; `npm run bench` measures it against three.js PMREM.
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "ggx.glsl"

uniform samplerCube uSource;      // radiance with a full mip chain
uniform highp sampler2D uSamples; // RGBA32F, one texel per sample: (l.x, l.y, l.z = n.l, lod)
uniform int uSampleCount;         // valid samples in uSamples (those with n.l > 0)
uniform int uFace;
uniform float uFaceSize;          // of this output level
uniform int uIntegrateSize;       // > 0: integrate over the source mip with this face size
uniform float uIntegrateLod;      // that mip's level
uniform float uAlpha;             // roughness^2 of this level (integration only)

out vec4 outColor;

vec3 integrateLobe(vec3 N) {
  vec3 sum = vec3(0.0);
  float weight = 0.0;
  float n = float(uIntegrateSize);
  for (int face = 0; face < 6; face++) {
    for (int j = 0; j < uIntegrateSize; j++) {
      for (int i = 0; i < uIntegrateSize; i++) {
        vec2 st = (vec2(float(i), float(j)) + 0.5) * (2.0 / n) - 1.0;
        vec3 d = cubeFaceDirection(face, st.x, st.y);
        float len2 = dot(d, d);
        vec3 L = d * inversesqrt(len2);
        float NoL = dot(N, L);
        if (NoL <= 0.0) continue;
        vec3 H = normalize(N + L);
        // Differential texel solid angle (2/n)^2 / |d|^3 (the exact atan form misbehaves
        // in nested loops on SwiftShader; see shProject.frag).
        float dOmega = (4.0 / (n * n)) / (len2 * sqrt(len2));
        float w = ggxD(max(dot(N, H), 0.0), uAlpha) * NoL * dOmega;
        sum += textureLod(uSource, L, uIntegrateLod).rgb * w;
        weight += w;
      }
    }
  }
  return sum / max(weight, 1e-12);
}

void main() {
  vec3 N = faceTexelDirection(uFace, uFaceSize);
  if (uIntegrateSize > 0) {
    outColor = vec4(integrateLobe(N), 1.0);
    return;
  }
  // The tangent frame of shaders/chunks/ggx.glsl's importanceSampleGgx.
  vec3 up = abs(N.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
  vec3 tx = normalize(cross(up, N));
  vec3 ty = cross(N, tx);
  vec3 sum = vec3(0.0);
  float weight = 0.0;
  for (int i = 0; i < uSampleCount; i++) {
    vec4 s = texelFetch(uSamples, ivec2(i, 0), 0);
    vec3 L = tx * s.x + ty * s.y + N * s.z;
    sum += textureLod(uSource, L, s.w).rgb * s.z;
    weight += s.z;
  }
  outColor = vec4(sum / max(weight, 1e-6), 1.0);
}
