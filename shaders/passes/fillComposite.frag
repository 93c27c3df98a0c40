#version 300 es
// The hole fill's last step, into the probe's map: data where there is data, else the
// prior times the pushed ratio (fillPush.frag, sampled by direction: continuous across
// face edges); the coverage blend of the extraction stays (mix by data coverage).
// Alpha = data coverage: the share of the texel that came from data of any probe.
precision highp float;
precision highp int;
precision highp sampler2DArray;

#include "cubeFace.glsl"
#include "fillPrior.glsl"

uniform sampler2DArray uData;
uniform samplerCube uPushed;     // pushed level 0 (half the face size)
uniform int uFace;
uniform float uFaceSize;

out vec4 outRadiance;

void main() {
  vec4 d = texelFetch(uData, ivec3(ivec2(gl_FragCoord.xy), uFace), 0);
  vec3 dir = faceTexelDirection(uFace, uFaceSize);
  if (d.a >= 1.0) {
    outRadiance = d;
    return;
  }
  vec3 fill = priorRadiance(dir) * textureLod(uPushed, dir, 0.0).rgb;
  outRadiance = vec4(mix(fill, d.rgb, d.a), d.a);
}
