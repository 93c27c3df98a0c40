#version 300 es
// The hole fill's push (Gortler et al. 1996, 3.4): from the coarsest level down, each
// level keeps its own pulled ratio where it is confident and takes the level above,
// bilinearly upsampled, elsewhere:  Q_k = mix(up(Q_k+1), P_k, a_k). The level above is
// read through the cube sampler by direction, so the upsampling is continuous across
// face edges (seamless cube filtering, always on in WebGL 2). The coarsest level takes
// ratio 1 (the prior itself) where a face holds no data at all. Ratios are bounded to
// half float range (a sun next to a dim prior).
precision highp float;
precision highp int;
precision highp sampler2DArray;

#include "cubeFace.glsl"

uniform sampler2DArray uPulled;  // the pyramid's level k
uniform samplerCube uAbove;      // the pushed level k + 1 (its base level)
uniform int uTop;                // 1: the coarsest level (no level above)
uniform int uFace;
uniform float uSize;             // this level's face size

out vec4 outPushed;

void main() {
  vec4 p = texelFetch(uPulled, ivec3(ivec2(gl_FragCoord.xy), uFace), 0);
  vec3 above = uTop != 0 ? vec3(1.0) : textureLod(uAbove, faceTexelDirection(uFace, uSize), 0.0).rgb;
  outPushed = vec4(min(mix(above, p.rgb, p.a), vec3(60000.0)), 1.0);
}
