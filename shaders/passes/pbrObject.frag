#version 300 es
// Cook-Torrance GGX with split-sum image-based lighting (Karis 2013), glTF metal-rough
// materials: diffuse from the irradiance cube (or SH9), specular from the prefiltered cube at the
// material's roughness times (F0 A + B) from the BRDF lookup, occlusion applied.
// Two lighting sets A and B are mixed linearly by uMixB (probe blending, or the static
// fallback cross-fading to captured light). The result, radiance in the capture's
// units, goes through the camera's own exposure and response so object and backdrop
// match (linear lighting, then the same output transform as the camera image).
precision highp float;
precision highp int;

#include "ggx.glsl"
#include "sh9.glsl"
#include "specularRead.glsl"

in vec3 vWorldPosition;
in vec3 vNormal;
in vec4 vTangent;
in vec2 vTexcoord;

uniform vec3 uCameraPosition;
uniform vec4 uBaseColorFactor;
uniform float uMetallicFactor;
uniform float uRoughnessFactor;
uniform vec3 uEmissiveFactor;
uniform float uNormalScale;
uniform float uOcclusionStrength;
uniform int uAlphaMode;     // ALPHA_MODE_OPAQUE, _MASK or _BLEND (objectRenderer.ts)
uniform float uAlphaCutoff;
uniform ivec4 uHasTexture;  // base colour, metallic-roughness, normal, occlusion
uniform int uHasEmissiveTexture;
uniform sampler2D uBaseColorTexture;  // sRGB texture (decoded on sampling)
uniform sampler2D uMetallicRoughnessTexture;
uniform sampler2D uNormalTexture;
uniform sampler2D uOcclusionTexture;
uniform sampler2D uEmissiveTexture;   // sRGB

uniform samplerCube uSpecularA;
uniform samplerCube uSpecularB;
uniform samplerCube uMirrorA;  // the radiance cubes: roughness 0 (specularRead.glsl)
uniform samplerCube uMirrorB;
uniform sampler2D uSh9A;  // 9 x 6 per-face rows, solid-angle sums in alpha
uniform sampler2D uSh9B;
uniform samplerCube uIrradianceA;  // irradiance / pi cubes (uDiffuseFromCube = 1)
uniform samplerCube uIrradianceB;
uniform int uDiffuseFromCube;      // 0: SH9 (the issue's choice), 1: the irradiance cube
uniform vec2 uRadianceScale;  // multiplies lighting A and B (units of each set)
uniform float uSpecularLevels;
uniform float uMixB;
uniform sampler2D uBrdfLut;

uniform int uMultiScatter;          // 1: energy-compensated split-sum (Fdez-Aguera 2019); 0: Karis 2013
uniform float uExposureSeconds;     // the current frame's: radiance -> sensor exposure
uniform sampler2D uForwardResponse; // 1024 x 1, RGB = f per channel: linear exposure [0,1] -> pixel value

out vec4 outColor;

vec3 shCoefficient(sampler2D sh, int k) {
  vec3 sum = vec3(0.0);
  float omega = 0.0;
  for (int f = 0; f < 6; f++) {
    sum += texelFetch(sh, ivec2(k, f), 0).rgb;
    omega += texelFetch(sh, ivec2(0, f), 0).a;
  }
  return sum * (4.0 * PI / omega);
}

vec3 irradiance(sampler2D sh, vec3 n) {
  vec3 L[9];
  for (int k = 0; k < 9; k++) L[k] = shCoefficient(sh, k);
  return max(sh9Irradiance(L, n), vec3(0.0));
}

void main() {
  vec4 base = uBaseColorFactor;
  if (uHasTexture.x != 0) base *= texture(uBaseColorTexture, vTexcoord);
  if (uAlphaMode == ALPHA_MODE_MASK && base.a < uAlphaCutoff) discard;
  float metallic = uMetallicFactor;
  float perceptualRoughness = uRoughnessFactor;
  if (uHasTexture.y != 0) {
    vec4 mr = texture(uMetallicRoughnessTexture, vTexcoord);
    perceptualRoughness *= mr.g;
    metallic *= mr.b;
  }
  perceptualRoughness = clamp(perceptualRoughness, 0.03, 1.0);
  vec3 n = normalize(vNormal);
  if (!gl_FrontFacing) n = -n;
  if (uHasTexture.z != 0) {
    vec3 t = normalize(vTangent.xyz - n * dot(n, vTangent.xyz));
    vec3 b = cross(n, t) * vTangent.w;
    vec3 tn = texture(uNormalTexture, vTexcoord).xyz * 2.0 - 1.0;
    tn.xy *= uNormalScale;
    n = normalize(mat3(t, b, n) * tn);
  }
  float ao = uHasTexture.w != 0 ? mix(1.0, texture(uOcclusionTexture, vTexcoord).r, uOcclusionStrength) : 1.0;
  vec3 v = normalize(uCameraPosition - vWorldPosition);
  float NoV = clamp(dot(n, v), 1e-4, 1.0);
  vec3 r = reflect(-v, n);
  vec3 f0 = mix(vec3(0.04), base.rgb, metallic);
  vec3 diffuseColour = base.rgb * (1.0 - metallic);
  vec2 ab = texture(uBrdfLut, vec2(NoV, perceptualRoughness)).rg;
  vec3 specA = readSpecular(uMirrorA, uSpecularA, uSpecularLevels, r, perceptualRoughness) * uRadianceScale.x;
  vec3 specB = readSpecular(uMirrorB, uSpecularB, uSpecularLevels, r, perceptualRoughness) * uRadianceScale.y;
  vec3 irrA = (uDiffuseFromCube != 0 ? PI * texture(uIrradianceA, n).rgb : irradiance(uSh9A, n)) * uRadianceScale.x;
  vec3 irrB = (uDiffuseFromCube != 0 ? PI * texture(uIrradianceB, n).rgb : irradiance(uSh9B, n)) * uRadianceScale.y;
  vec3 prefiltered = mix(specA, specB, uMixB);
  vec3 irr = mix(irrA, irrB, uMixB) / PI;
  vec3 specular;
  vec3 diffuse;
  if (uMultiScatter != 0) {
    // Fdez-Aguera 2019, "A Multiple-Scattering Microfacet Model for Real-Time Image-based
    // Lighting": single scattering loses energy on rough surfaces (a white rough metal
    // sphere in a uniform room darkens); add the lost part back with the average Fresnel.
    vec3 fssEss = f0 * ab.x + ab.y;
    float ess = ab.x + ab.y;
    float ems = 1.0 - ess;
    vec3 fAvg = f0 + (1.0 - f0) / 21.0;
    vec3 fmsEms = ems * fssEss * fAvg / (1.0 - fAvg * ems);
    vec3 kd = diffuseColour * (1.0 - fssEss - fmsEms);
    specular = fssEss * prefiltered + fmsEms * irr;
    diffuse = kd * irr;
  } else {
    specular = prefiltered * (f0 * ab.x + ab.y);
    diffuse = diffuseColour * irr;
  }
  vec3 emissive = uEmissiveFactor;
  if (uHasEmissiveTexture != 0) emissive *= texture(uEmissiveTexture, vTexcoord).rgb;
  // Emissive 1 shows as full scale whatever the exposure (a lamp reads as white).
  vec3 radiance = (diffuse + specular) * ao + emissive / uExposureSeconds;
  // Camera output transform: exposure, saturation, the camera's response.
  vec3 x = clamp(radiance * uExposureSeconds, 0.0, 1.0);
  vec3 y = vec3(texture(uForwardResponse, vec2(x.r * (1023.0 / 1024.0) + 0.5 / 1024.0, 0.5)).r,
                texture(uForwardResponse, vec2(x.g * (1023.0 / 1024.0) + 0.5 / 1024.0, 0.5)).g,
                texture(uForwardResponse, vec2(x.b * (1023.0 / 1024.0) + 0.5 / 1024.0, 0.5)).b);
  outColor = vec4(y, uAlphaMode == ALPHA_MODE_BLEND ? base.a : 1.0);
}
