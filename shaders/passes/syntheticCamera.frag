#version 300 es
// Simulated phone camera (web/src/sources/synthetic/sensor.ts): for each pixel, the
// ray through its centre, the panorama's radiance there, exposure and gain, shot and
// read noise, saturation, the response curve, 8-bit quantisation.
precision highp float;
precision highp int;

#include "hash.glsl"
#include "equirect.glsl"
#include "quat.glsl"
#include "response.glsl"

uniform highp sampler2D uPanorama;  // RGBA32F linear radiance, NEAREST
uniform ivec2 uPanoramaSize;
uniform vec4 uIntrinsics;           // fx, fy, cx, cy in pixels (y down)
uniform ivec2 uImageSize;
uniform vec4 uOrientation;          // worldFromCamera (x, y, z, w), the true pose
uniform float uGain;                // exposureSeconds * radianceScale * iso / 100
uniform float uShotScale;           // (iso / 100) / fullWell
uniform float uReadNoise;
uniform ivec3 uCurveKind;           // per channel: 0 sRGB, 1 S-curve, 2 shoulder (response.glsl)
uniform vec2 uCurveParams[3];       // per channel: (gamma, contrast) or (k, 0)
uniform uint uSeed;
uniform uint uFrame;
uniform int uNoise;

out vec4 outColor;

void main() {
  // gl_FragCoord has its origin at the bottom; image rows count from the top.
  int px = int(gl_FragCoord.x);
  int rowFromTop = uImageSize.y - 1 - int(gl_FragCoord.y);
  vec2 centre = vec2(float(px) + 0.5, float(rowFromTop) + 0.5);
  vec3 ray = vec3((centre.x - uIntrinsics.z) / uIntrinsics.x, -(centre.y - uIntrinsics.w) / uIntrinsics.y, -1.0);
  vec3 d = normalize(quatRotate(uOrientation, ray));
  vec3 radiance = sampleEquirect(uPanorama, uPanoramaSize, d);
  uint pixel = uint(rowFromTop * uImageSize.x + px);
  vec3 code;
  for (int c = 0; c < 3; c++) {
    float x = radiance[c] * uGain;
    if (uNoise != 0) x += sqrt(max(x, 0.0) * uShotScale + uReadNoise * uReadNoise) * hashNormal(uSeed, uFrame, pixel * 3u + uint(c));
    code[c] = floor(255.0 * responseEncode(uCurveKind[c], uCurveParams[c], x) + 0.5);
  }
  outColor = vec4(code / 255.0, 1.0);
}
