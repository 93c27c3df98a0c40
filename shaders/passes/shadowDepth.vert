#version 300 es
// The placed object's depth seen from one shadow direction (shadowSpace.glsl), into one
// layer of the ground shadow's map array. A source slot without a light draws nothing.
#include "shadowSpace.glsl"
layout(location = ATTRIBUTE_POSITION) in vec3 aPosition;

uniform mat4 uWorldFromModel;
uniform int uLayer;
uniform vec4 uBoundingSphere;  // world centre, radius
layout(std140) uniform CompactSources { vec4 uSources[2 * COMPACT_SOURCE_COUNT]; };

void main() {
  vec4 l = shadowDirection(uLayer, uSources);
  vec3 world = (uWorldFromModel * vec4(aPosition, 1.0)).xyz;
  gl_Position = l.w > 0.0 ? vec4(shadowSpace(world, l.xyz, uBoundingSphere.xyz, uBoundingSphere.w), 1.0) : vec4(2.0, 2.0, 2.0, 1.0);
}
