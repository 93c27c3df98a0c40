#version 300 es
// Diffuse irradiance as a small cube map, the thesis's own alternative to SH (3.3.5): E(n)
// / pi, the cosine-weighted mean of the radiance over the hemisphere around n,
//   E(n) / pi = sum_l L(l) max(n.l, 0) dOmega / sum_l max(n.l, 0) dOmega,
// summed over every texel of a small mip of the radiance (uIntegrateSize texels a face;
// with sources off 32: 6144 texels). Exact at that resolution: the solid-angle mip chain keeps a sun's
// energy there, and the cosine lobe is smooth enough that moving a sun by half a 32-px
// texel changes little (the 16-px mip erred 3% on rooitou_park, the 32-px 0.7%; cosine
// importance sampling with 1024 samples over the chain, as before, erred by 13% there,
// a few samples hitting or missing the sun). With compact sources taken out the sum runs
// over the residual's 16-px mip (1536 texels) and shading adds each source's cosine lobe
// in closed form where it reads this cube (compactSourcesIrradianceOverPi): a sun kept in
// a 16-px cube would be interpolated across its terminator, up to h / 4 of its peak.
precision highp float;
precision highp int;

#include "cubeFace.glsl"

uniform samplerCube uSource;  // radiance, or the residual with sources taken out; full mip chain
uniform int uFace;
uniform float uFaceSize;
uniform int uIntegrateSize;
uniform float uIntegrateLod;  // the mip with uIntegrateSize texels a face

out vec4 outColor;

void main() {
  vec3 N = faceTexelDirection(uFace, uFaceSize);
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
        // Differential texel solid angle (2/n)^2 / |d|^3 (see ggxPrefilter.frag).
        float w = NoL * (4.0 / (n * n)) / (len2 * sqrt(len2));
        sum += textureLod(uSource, L, uIntegrateLod).rgb * w;
        weight += w;
      }
    }
  }
  outColor = vec4(sum / max(weight, 1e-12), 1.0);
}
