#version 300 es
// The floor square around the placed object (groundShadowRatio.frag's), in the camera's clip space.
uniform mat4 uClipFromWorld;
uniform vec4 uFloor;  // world centre (on the floor), half side
out vec2 vUv;
void main() {
  vUv = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));  // a strip of 4
  gl_Position = uClipFromWorld * vec4(uFloor.xyz + vec3((2.0 * vUv.x - 1.0) * uFloor.w, 0.0, (2.0 * vUv.y - 1.0) * uFloor.w), 1.0);
}
