#version 300 es
// The platform's reflection cube map (WebXR getReflectionCubeMap) into the capture's
// RGBA16F cube, in the capture's space: our texel at direction d reads the platform's
// cube at R d, R the rotation from the capture's reference space into the light probe's
// (XRLightProbe.probeSpace). An 'srgba8' cube is an SRGB8_ALPHA8 texture, which the
// sampler decodes to linear; an 'rgba16f' one is linear already (Lighting Estimation
// API, XRReflectionFormat). Alpha 1.
precision highp float;
precision highp int;

#include "cubeFace.glsl"

uniform samplerCube uSource;     // bound with a LINEAR sampler object (its own filters untouched)
uniform mat3 uProbeFromCapture;
uniform int uFace;
uniform float uFaceSize;

out vec4 outRadiance;

void main() {
  vec3 d = faceTexelDirection(uFace, uFaceSize);
  outRadiance = vec4(max(textureLod(uSource, uProbeFromCapture * d, 0.0).rgb, vec3(0.0)), 1.0);
}
