#version 300 es
// glTF object vertices to the camera's clip space; world-space normal, tangent frame, uv.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aTangent;
layout(location = 3) in vec2 aTexcoord;

uniform mat4 uClipFromWorld;
uniform mat4 uWorldFromModel;
uniform mat3 uNormalFromModel;  // inverse transpose of the upper 3x3

out vec3 vWorldPosition;
out vec3 vNormal;
out vec4 vTangent;
out vec2 vTexcoord;

void main() {
  vec4 world = uWorldFromModel * vec4(aPosition, 1.0);
  vWorldPosition = world.xyz;
  vNormal = normalize(uNormalFromModel * aNormal);
  vTangent = vec4(normalize(mat3(uWorldFromModel) * aTangent.xyz), aTangent.w);
  vTexcoord = aTexcoord;
  gl_Position = uClipFromWorld * world;
}
