#version 300 es
// The hole fill's prior, step 2: solves P_c(y) = alpha_c + beta_c y from the six
// faces' sums (fillPriorSums.frag), per channel, with a ridge on beta (lambda x sum w):
// with data only near the horizon the height gradient is poorly constrained, and the
// ridge pulls it towards a flat mean; with data everywhere it shrinks beta by ~13%.
// beta is then bounded to |beta| <= 0.8 alpha (zenith-to-nadir ratio at most 9: a sky
// over dark ground, a lit ceiling over a floor) and alpha refitted so the prior keeps
// the data's weighted mean. Output 2 x 1: texel 0 alpha, texel 1 beta.
// With the platform's estimate as the prior (uPriorKind 1, its SH, or 2, its cube):
// texel 0 = k = sum w L / sum w P per channel (its scale and white balance brought to
// the capture's; 1 without data), texel 1 = 0.
precision highp float;
precision highp int;

uniform sampler2D uSums;      // 6 x 4
uniform float uRidge;         // lambda
uniform int uPriorKind;       // 0 fitted up/down, 1 and 2 the platform's estimate (SH, cube)

out vec4 outCoefficients;

void main() {
  vec4 s0 = vec4(0.0);
  vec3 z = vec3(0.0), yz = vec3(0.0);
  for (int f = 0; f < 6; f++) {
    s0 += texelFetch(uSums, ivec2(f, 0), 0);
    z += texelFetch(uSums, ivec2(f, 1), 0).rgb;
    yz += texelFetch(uSums, ivec2(f, 2), 0).rgb;
  }
  float w = s0.x, y = s0.y, yy = s0.z;
  vec3 alpha = vec3(0.0), beta = vec3(0.0);
  if (uPriorKind != 0) {
    vec3 wp = vec3(0.0);
    for (int f = 0; f < 6; f++) wp += texelFetch(uSums, ivec2(f, 3), 0).rgb;
    alpha = w > 0.0 ? z / max(wp, vec3(1e-30)) : vec3(1.0);
  } else if (w > 0.0) {
    float det = w * (yy + uRidge * w) - y * y;
    beta = det > 0.0 ? (w * yz - y * z) / det : vec3(0.0);
    vec3 a0 = (z - y * beta) / w;
    beta = clamp(beta, -0.8 * max(a0, vec3(0.0)), 0.8 * max(a0, vec3(0.0)));
    alpha = (z - y * beta) / w;
  }
  outCoefficients = vec4(int(gl_FragCoord.x) == 0 ? alpha : beta, 1.0);
}
