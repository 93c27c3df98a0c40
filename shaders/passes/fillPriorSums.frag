#version 300 es
// The hole fill's prior, step 1: per face of the data layer (RGB radiance, A data
// coverage), the sums of the weighted least-squares fit of radiance against the
// direction's height y, weights w = solid angle x data coverage. Output 6 x 4 RGBA32F,
// column = face: row 0 (sum w, sum w y, sum w y^2, 0), row 1 sum w L, row 2 sum w y L,
// row 3 sum w P where P is the platform's estimate (fillPrior.glsl, kinds 1 and 2).
precision highp float;
precision highp int;
precision highp sampler2DArray;

#include "cubeFace.glsl"
#include "fillPrior.glsl"

uniform sampler2DArray uData;
uniform int uFaceSize;

out vec4 outSums;

void main() {
  int face = int(gl_FragCoord.x);
  int row = int(gl_FragCoord.y);
  float n = float(uFaceSize);
  vec4 sums = vec4(0.0);
  for (int j = 0; j < uFaceSize; j++) {
    for (int i = 0; i < uFaceSize; i++) {
      vec4 d = texelFetch(uData, ivec3(i, j, face), 0);
      if (d.a <= 0.0) continue;
      vec2 st0 = vec2(float(i), float(j)) * (2.0 / n) - 1.0;
      float w = texelSolidAngle(st0, st0 + 2.0 / n) * d.a;
      vec3 dir = normalize(cubeFaceDirection(face, st0.x + 1.0 / n, st0.y + 1.0 / n));
      float y = dir.y;
      if (row == 0) sums += vec4(w, w * y, w * y * y, 0.0);
      else if (row == 1) sums.rgb += w * d.rgb;
      else if (row == 2) sums.rgb += w * y * d.rgb;
      else if (uPriorKind != 0) sums.rgb += w * platformRadiance(dir);
    }
  }
  outSums = sums;
}
