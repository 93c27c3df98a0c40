#version 300 es
// The camera image under the object darkened by E_unblocked / E (groundShadowRatio.frag)
// as displayed: black at alpha 1 - q^(1/gamma), blended over (web/src/common/groundShadow.ts).
// The outer quarter of the square fades to no shadow.
precision highp float;
uniform highp sampler2D uRatio;
in vec2 vUv;
out vec4 outColor;
void main() {
  float q = clamp(texture(uRatio, vUv).r, 0.0, 1.0);
  float edge = max(abs(2.0 * vUv.x - 1.0), abs(2.0 * vUv.y - 1.0));
  float shown = mix(1.0, pow(q, 1.0 / GROUND_SHADOW_DISPLAY_GAMMA), 1.0 - smoothstep(0.75, 1.0, edge));
  outColor = vec4(0.0, 0.0, 0.0, 1.0 - shown);
}
