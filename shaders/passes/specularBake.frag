#version 300 es
// A prefiltered level with the compact sources added back at the level's roughness
// (compactSources.glsl): the specular cube as any other renderer expects it, for the
// exports, which cannot shade the lights themselves.
precision highp float;
precision highp int;

#include "cubeFace.glsl"
#include "ggx.glsl"
#include "compactSources.glsl"

uniform samplerCube uSpecular;
uniform float uLevel;
uniform float uRoughness;  // perceptual, the level's
uniform int uFace;
uniform float uFaceSize;   // of this level
layout(std140) uniform CompactSources { vec4 uSources[2 * COMPACT_SOURCE_COUNT]; };

out vec4 outColor;

void main() {
  vec3 d = faceTexelDirection(uFace, uFaceSize);
  outColor = vec4(textureLod(uSpecular, d, uLevel).rgb + compactSourcesSpecular(uSources, d, uRoughness), 1.0);
}
