#version 300 es
// One level of a radiance cube's mip chain from the level below, weighted by solid angle
// (generateMipmap averages texels with equal weights, so a sun near a face corner, where
// texels are small, gained energy in the coarse mips: +5% at 16 px and +14% at 8 px on
// rooitou_park). Two kernels (CubeDownsamplePass says which the app uses, and why):
//  - uKernel 0: the 2 x 2 children, each weighted by its exact solid angle: the level's
//    energy is exactly the finer level's (a box on the sphere).
//  - uKernel 1: 4 x 4 children around the texel with tent weights (1 3 3 1) / 8 per axis
//    times solid angle, read by direction so the kernel crosses face edges (seamless
//    cube sampling): a smoother, seam-aware chain for filtered importance sampling.
precision highp float;
precision highp int;

#include "cubeFace.glsl"

uniform samplerCube uSource;  // base level = the finer level (useLevels): one level sampled
uniform int uFace;
uniform float uFaceSize;      // of the level rendered (the source is twice that)
uniform int uKernel;

out vec4 outColor;

void main() {
  vec2 texel = floor(gl_FragCoord.xy);
  float n = 2.0 * uFaceSize;  // children per face side
  vec2 first = 2.0 * texel;   // the first child
  int lo = uKernel == 0 ? 0 : -1;
  int hi = uKernel == 0 ? 1 : 2;
  vec4 sum = vec4(0.0);  // alpha too: a radiance map's coverage, averaged like the radiance
  float weight = 0.0;
  for (int b = lo; b <= hi; b++) {
    for (int a = lo; a <= hi; a++) {
      vec2 c = first + vec2(float(a), float(b));  // child texel (may lie past the face edge)
      vec2 st0 = c * (2.0 / n) - 1.0;
      vec2 st1 = st0 + 2.0 / n;
      vec2 st = 0.5 * (st0 + st1);
      float omega;
      if (uKernel == 0) {
        omega = texelSolidAngle(st0, st1);
      } else {
        // Differential solid angle at the child's centre (past the edge the face plane's
        // measure is still the right weight for the direction it points to).
        vec3 d = cubeFaceDirection(uFace, st.x, st.y);
        float len2 = dot(d, d);
        omega = (4.0 / (n * n)) / (len2 * sqrt(len2));
        float tx = (a == 0 || a == 1) ? 3.0 : 1.0;
        float ty = (b == 0 || b == 1) ? 3.0 : 1.0;
        omega *= tx * ty;
      }
      sum += textureLod(uSource, cubeFaceDirection(uFace, st.x, st.y), 0.0) * omega;
      weight += omega;
    }
  }
  outColor = sum / weight;
}
