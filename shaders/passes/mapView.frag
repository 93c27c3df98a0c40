#version 300 es
// The probe's map seen from a kept image's view, beside the image itself, for the drift
// correction's registration (issue #16; capture/driftCorrection.ts): per pixel of a
// small registration image (row 0 = image top),
//   R: the camera's grey, G: the map's grey, B: the map's data coverage.
// Both greys are linear luminance in the image's exposure (the camera's through f^-1,
// the map's radiance times the exposure), clipped at 1 and raised to 1/2.2 (a roughly
// perceptual spacing, so dark and bright texture count alike); a clipped camera pixel is
// 1, which the registration leaves out. ECC is invariant to gain and offset, so an
// exposure off by a factor does not matter.
precision highp float;

#include "quat.glsl"
#include "radiometry.glsl"

uniform samplerCube uRadiance;       // the probe's map (RGB radiance, A coverage)
uniform sampler2D uImage;            // the kept image, RGBA8, row 0 = image top
uniform sampler2D uInverseResponse;  // 256 x 1, f^-1 per channel
uniform vec4 uWorldFromCamera;       // the orientation the map is rendered with
uniform vec4 uIntrinsics;            // of the registration image (pixels, corner origin)
uniform vec2 uSize;                  // registration image size
uniform float uExposureSeconds;

out vec4 outGrey;

const vec3 kLuminance = LUMINANCE_WEIGHTS;

float encodeGrey(float linear) { return linear >= 1.0 ? 1.0 : pow(max(linear, 0.0), 1.0 / 2.2); }

void main() {
  vec2 px = vec2(gl_FragCoord.x, uSize.y - gl_FragCoord.y);  // pixel centre, y down
  // web/src/sources/frame.ts: the camera looks down -Z, +Y up, image y down.
  vec3 ray = vec3((px.x - uIntrinsics.z) / uIntrinsics.x, -(px.y - uIntrinsics.w) / uIntrinsics.y, -1.0);
  vec4 map = textureLod(uRadiance, normalize(quatRotate(uWorldFromCamera, ray)), 0.0);
  // The camera: a 2 x 2 box over the (twice as large) kept image.
  vec3 sum = vec3(0.0);
  bool clipped = false;
  for (int k = 0; k < 4; k++) {
    vec2 offset = vec2(float(k & 1), float(k >> 1)) * 0.5 - 0.25;
    vec3 y = texture(uImage, (px + offset) / uSize).rgb;
    clipped = clipped || any(greaterThanEqual(y, vec3(254.5 / 255.0)));
    sum += inverseResponse(uInverseResponse, y);
  }
  float camera = clipped ? 1.0 : encodeGrey(dot(kLuminance, sum * 0.25));
  outGrey = vec4(camera, encodeGrey(dot(kLuminance, map.rgb) * uExposureSeconds), map.a, 1.0);
}
