#version 300 es
// Draws the camera image as the background, fitted into the viewport with its aspect
// kept (letterboxed); the image's row 0 is its top.
precision highp float;

uniform sampler2D uImage;
uniform vec4 uViewportRect;  // x, y, width, height of the image area in pixels (origin bottom-left)

out vec4 outColor;

void main() {
  vec2 uv = (gl_FragCoord.xy - uViewportRect.xy) / uViewportRect.zw;
  if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) {
    outColor = vec4(0.05, 0.06, 0.08, 1.0);
    return;
  }
  outColor = vec4(texture(uImage, vec2(uv.x, 1.0 - uv.y)).rgb, 1.0);
}
