#version 300 es
// The thesis's SDR baseline (4.4): every frame is projected as it comes, no cones, no
// accumulation; a texel keeps the first value written, by blending with
// glBlendFunc(ONE_MINUS_DST_ALPHA, DST_ALPHA) and alpha MAX. Values are linearised
// with f^-1 and divided by the exposure time, so they never exceed 1 / t: the clip.
precision highp float;
precision highp int;

#include "quat.glsl"
#include "cubeFace.glsl"
#include "camera.glsl"
#include "radiometry.glsl"

uniform sampler2D uImage;
uniform sampler2D uInverseResponse;
uniform int uFace;
uniform float uFaceSize;
uniform vec4 uCameraFromWorld;
uniform vec4 uIntrinsics;
uniform vec2 uImageSize;
uniform float uExposureSeconds;

out vec4 outColor;

void main() {
  vec3 dir = faceTexelDirection(uFace, uFaceSize);
  vec2 uv;
  if (!projectToImage(uCameraFromWorld, uIntrinsics, dir, uv)) discard;
  if (any(lessThan(uv, vec2(0.0))) || any(greaterThanEqual(uv, uImageSize))) discard;
  vec3 y = texture(uImage, uv / uImageSize).rgb;
  outColor = vec4(inverseResponse(uInverseResponse, y) / uExposureSeconds, 1.0);
}
