// The hole fill's prior (capture/holeFill.ts), what a hole shows where no data is near:
//   kind 0, fitted: radiance as a linear function of the direction's height,
//     P_c(y) = alpha_c + beta_c y per channel, fitted to the data layer by weighted least
//     squares (fillPriorSums.frag, fillPriorSolve.frag);
//   kind 1, the platform's estimate (WebXR light estimation's SH9 radiance), brought to
//     the capture's scale per channel: P_c(d) = k_c max(SH_c(d), floor), k_c fitted on
//     the data layer (weighted ratio of sums);
//   kind 2, the platform's reflection cube map (WebXR getReflectionCubeMap, copied into
//     our space by platformCubeCopy.frag), at the capture's scale the same way:
//     P_c(d) = k_c cube_c(d).
// uPrior: 2 x 1, texel 0 = alpha (kind 0) or k (kinds 1, 2), texel 1 = beta (kind 0).
#include "sh9.glsl"

uniform sampler2D uPrior;
uniform int uPriorKind;
uniform vec3 uPlatformSh[9];  // radiance SH9, coefficient k's RGB at [k] (WebXR's order)
uniform samplerCube uPlatformCube;  // kind 2 (an empty cube otherwise: its unit stays a cube's)

// The platform's estimate at a direction. SH: kept above 5% of its mean (band-2 SH of a
// bright window rings negative elsewhere).
vec3 platformRadiance(vec3 dir) {
  if (uPriorKind == 2) return max(textureLod(uPlatformCube, dir, 0.0).rgb, vec3(0.0));
  float y[9];
  sh9Basis(normalize(dir), y);
  vec3 l = vec3(0.0);
  for (int k = 0; k < 9; k++) l += uPlatformSh[k] * y[k];
  return max(l, 0.05 * max(uPlatformSh[0] * y[0], vec3(0.0)));
}

vec3 priorRadiance(vec3 dir) {
  vec3 a = texelFetch(uPrior, ivec2(0, 0), 0).rgb;
  if (uPriorKind != 0) return a * platformRadiance(dir);
  vec3 beta = texelFetch(uPrior, ivec2(1, 0), 0).rgb;
  return a + beta * normalize(dir).y;
}

// The ratio data / prior the pyramid carries (the prior is positive where any data
// exists; a black map gives 0).
vec3 priorRatio(vec3 radiance, vec3 prior) {
  return radiance / max(prior, vec3(1e-30));
}
