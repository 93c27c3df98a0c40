// Robertson et al. 2003 weight, in the thesis's form for values in [0, 1] (eq. 4.5):
// w(y) = exp(-4 (y - 0.5)^2 / 0.5^2): trusts mid-range values, distrusts the ends.
vec3 robertsonWeight(vec3 y) {
  vec3 d = y - 0.5;
  return exp(-4.0 * d * d / 0.25);
}

// Inverse camera response f^-1 as a 256 x 1 lookup (one texel per 8-bit code),
// per channel (thesis listing 4.2).
vec3 inverseResponse(sampler2D table, vec3 y) {
  ivec3 code = clamp(ivec3(floor(y * 255.0 + 0.5)), 0, 255);
  return vec3(texelFetch(table, ivec2(code.r, 0), 0).r, texelFetch(table, ivec2(code.g, 0), 0).g, texelFetch(table, ivec2(code.b, 0), 0).b);
}
