// GGX / Trowbridge-Reitz microfacet maths (Walter et al. 2007; Karis 2013, "Real Shading
// in Unreal Engine 4"). alpha = perceptualRoughness^2.
const float PI = 3.141592653589793;

float ggxD(float NoH, float alpha) {
  float a2 = alpha * alpha;
  float d = NoH * NoH * (a2 - 1.0) + 1.0;
  return a2 / (PI * d * d);
}

// Hammersley point i of n (radical inverse in base 2).
vec2 hammersley(uint i, uint n) {
  uint b = (i << 16u) | (i >> 16u);
  b = ((b & 0x55555555u) << 1u) | ((b & 0xAAAAAAAAu) >> 1u);
  b = ((b & 0x33333333u) << 2u) | ((b & 0xCCCCCCCCu) >> 2u);
  b = ((b & 0x0F0F0F0Fu) << 4u) | ((b & 0xF0F0F0F0u) >> 4u);
  b = ((b & 0x00FF00FFu) << 8u) | ((b & 0xFF00FF00u) >> 8u);
  return vec2(float(i) / float(n), float(b) * 2.3283064365386963e-10);
}

// GGX-distributed half vector around N for the sample point xi (pdf of H: D(h) (n.h)).
vec3 importanceSampleGgx(vec2 xi, vec3 N, float alpha) {
  float phi = 2.0 * PI * xi.x;
  float cosTheta = sqrt((1.0 - xi.y) / (1.0 + (alpha * alpha - 1.0) * xi.y));
  float sinTheta = sqrt(1.0 - cosTheta * cosTheta);
  vec3 h = vec3(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta);
  vec3 up = abs(N.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
  vec3 tx = normalize(cross(up, N));
  vec3 ty = cross(N, tx);
  return normalize(tx * h.x + ty * h.y + N * h.z);
}

// Smith-Schlick G for IBL, k = alpha / 2 (Karis 2013, "Real Shading in Unreal Engine 4").
float smithGgxIbl(float NoV, float NoL, float alpha) {
  float k = alpha / 2.0;
  float gv = NoV / (NoV * (1.0 - k) + k);
  float gl = NoL / (NoL * (1.0 - k) + k);
  return gv * gl;
}
