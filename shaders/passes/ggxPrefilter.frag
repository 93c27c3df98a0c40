#version 300 es
// Specular prefilter for split-sum IBL (Karis 2013), one mip level of the output cube:
// with n = v = r, the radiance convolved with the GGX lobe of the level's roughness,
// weighted by n.l:
//   P(n) = sum_k L(l_k) (n.l_k) / sum_k (n.l_k),   h_k ~ GGX(alpha), l_k = reflect(-n, h_k)
// Filtered importance sampling (Krivanek and Colbert 2007): each sample reads the
// source's mip chain at the level whose texel solid angle matches the sample's, so a
// few hundred samples give a smooth result. The samples (l_k in the tangent frame of
// n, and their source LOD) are the same for every texel of a level and come from a
// table made once on the CPU (web/src/ibl/ggxSamples.ts); the shader rotates them.
// Why this and not Manson and Sloan 2016: it needs no precomputed filter tables and
// every level is exact in expectation; `npm run bench` measures it against three.js PMREM.
precision highp float;
precision highp int;

#include "cubeFace.glsl"

uniform samplerCube uSource;      // radiance with a full mip chain
uniform highp sampler2D uSamples; // RGBA32F, one texel per sample: (l.x, l.y, l.z = n.l, lod)
uniform int uSampleCount;         // valid samples in uSamples (those with n.l > 0)
uniform int uFace;
uniform float uFaceSize;          // of this output level

out vec4 outColor;

void main() {
  vec3 N = faceTexelDirection(uFace, uFaceSize);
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
