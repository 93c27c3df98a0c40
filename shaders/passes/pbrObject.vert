#version 300 es
// glTF object vertices to the camera's clip space; world-space normal, tangent frame, the
// two UV sets and the vertex colour (COLOR_0; a constant white when the primitive has none).
// Attribute locations come from web/src/gpu/shaderConstants.ts (ATTRIBUTE_*).
layout(location = ATTRIBUTE_POSITION) in vec3 aPosition;
layout(location = ATTRIBUTE_NORMAL) in vec3 aNormal;
layout(location = ATTRIBUTE_TANGENT) in vec4 aTangent;
layout(location = ATTRIBUTE_TEXCOORD) in vec2 aTexcoord;
layout(location = ATTRIBUTE_TEXCOORD1) in vec2 aTexcoord1;
layout(location = ATTRIBUTE_COLOR) in vec4 aColor;

uniform mat4 uClipFromWorld;
uniform mat4 uWorldFromModel;
uniform mat3 uNormalFromModel;  // inverse transpose of the upper 3x3

out vec3 vWorldPosition;
out vec3 vNormal;
out vec4 vTangent;
out vec2 vTexcoord;
out vec2 vTexcoord1;
out vec4 vColor;

void main() {
  vec4 world = uWorldFromModel * vec4(aPosition, 1.0);
  vWorldPosition = world.xyz;
  vNormal = normalize(uNormalFromModel * aNormal);
  vTangent = vec4(normalize(mat3(uWorldFromModel) * aTangent.xyz), aTangent.w);
  vTexcoord = aTexcoord;
  vTexcoord1 = aTexcoord1;
  vColor = aColor;
  gl_Position = uClipFromWorld * world;
}
