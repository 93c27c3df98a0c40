#version 300 es
// Ground truth (and the IBL tests' and bench's input): a cube map made from an
// equirectangular panorama by area integration, each texel the solid-angle-weighted mean
// of the panorama over the texel: uSubsamples^2 points on a regular grid inside the
// texel, each weighted by its differential solid angle (2 / (n N))^2 / |d|^3, each a
// bilinear read of the panorama. uSubsamples is chosen (EquirectToCubePass) so the points
// are at most half a panorama pixel apart, so a sun a few panorama pixels wide lands in
// the cube with its energy: point sampling at texel centres gave rooitou_park's cube 21%
// (128 px) and 34% (64 px) more mean luminance than the panorama, or a sun could be missed.
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "equirect.glsl"

uniform highp sampler2D uPanorama;  // RGBA32F, NEAREST
uniform ivec2 uPanoramaSize;
uniform int uFace;
uniform float uFaceSize;
uniform int uSubsamples;
uniform float uScale;

out vec4 outRadiance;

void main() {
  vec2 texel = floor(gl_FragCoord.xy);
  float n = float(uSubsamples);
  vec3 sum = vec3(0.0);
  float weight = 0.0;
  for (int j = 0; j < uSubsamples; j++) {
    for (int i = 0; i < uSubsamples; i++) {
      vec2 st = (texel + (vec2(float(i), float(j)) + 0.5) / n) * (2.0 / uFaceSize) - 1.0;
      vec3 d = cubeFaceDirection(uFace, st.x, st.y);
      float len2 = dot(d, d);
      float w = 1.0 / (len2 * sqrt(len2));
      sum += sampleEquirect(uPanorama, uPanoramaSize, d * inversesqrt(len2)) * w;
      weight += w;
    }
  }
  outRadiance = vec4(sum / weight * uScale, 1.0);
}
