#version 300 es
// Diffuse irradiance as a small cube map, the thesis's own alternative to SH (3.3.5:
// "the same GGX filtering method also to generate an irradiance map"): E(n) / pi, the
// cosine-weighted mean of the radiance over the hemisphere around n, by cosine-
// distributed importance sampling with filtered importance sampling's LOD selection
// (pdf = cos / pi). No band limit, so bright windows and suns keep their shape.
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "ggx.glsl"

uniform samplerCube uSource;  // radiance with a full mip chain
uniform float uSourceSize;
uniform int uFace;
uniform float uFaceSize;
uniform int uSampleCount;

out vec4 outColor;

void main() {
  vec3 N = faceTexelDirection(uFace, uFaceSize);
  vec3 up = abs(N.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
  vec3 tx = normalize(cross(up, N));
  vec3 ty = cross(N, tx);
  float omegaP = 4.0 * PI / (6.0 * uSourceSize * uSourceSize);
  vec3 sum = vec3(0.0);
  uint count = uint(uSampleCount);
  for (uint i = 0u; i < count; i++) {
    vec2 xi = hammersley(i, count);
    float phi = 2.0 * PI * xi.x;
    float cosTheta = sqrt(1.0 - xi.y);
    float sinTheta = sqrt(xi.y);
    vec3 L = tx * (sinTheta * cos(phi)) + ty * (sinTheta * sin(phi)) + N * cosTheta;
    float pdf = cosTheta / PI;
    float omegaS = 1.0 / (float(count) * pdf + 1e-6);
    float lod = clamp(0.5 * log2(omegaS / omegaP) + 1.0, 0.0, max(log2(uSourceSize) - 2.0, 0.0));
    sum += textureLod(uSource, L, lod).rgb;
  }
  // Cosine-weighted mean = E(n) / pi (the estimator's cos / pdf is pi).
  outColor = vec4(sum / float(count), 1.0);
}
