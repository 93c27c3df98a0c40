#version 300 es
// Ground truth (and the IBL tests' input): a cube map made from an equirectangular
// panorama, sampled bilinearly at each texel centre's direction, the same point
// sampling the capture passes use.
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "equirect.glsl"

uniform highp sampler2D uPanorama;  // RGBA32F, NEAREST
uniform ivec2 uPanoramaSize;
uniform int uFace;
uniform float uFaceSize;
uniform float uScale;

out vec4 outRadiance;

void main() {
  vec3 d = faceTexelDirection(uFace, uFaceSize);
  outRadiance = vec4(sampleEquirect(uPanorama, uPanoramaSize, d) * uScale, 1.0);
}
