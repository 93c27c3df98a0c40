#version 300 es
// Cook-Torrance GGX with split-sum image-based lighting (Karis 2013), glTF metal-rough
// materials: diffuse from the irradiance cube (or SH9), specular from the prefiltered cube at the
// material's roughness times (F0 A + B) from the BRDF lookup, occlusion applied.
// Two lighting sets A and B are mixed linearly by uMixB (probe blending, or the static
// fallback cross-fading to captured light). The result, radiance in the capture's
// units, goes through the camera's own exposure and response so object and backdrop
// match (linear lighting, then the same output transform as the camera image).
// Each texture slot reads its own UV set (TEXCOORD_0 or _1) through its own
// KHR_texture_transform; COLOR_0 multiplies the base colour. KHR_materials_unlit shows
// the base colour as is (display-referred, as three.js's MeshBasicMaterial), and
// KHR_materials_pbrSpecularGlossiness shades with its specular colour as F0.
precision highp float;
precision highp int;

#include "ggx.glsl"
#include "sh9.glsl"
#include "specularRead.glsl"

in vec3 vWorldPosition;
in vec3 vNormal;
in vec4 vTangent;
in vec2 vTexcoord;
in vec2 vTexcoord1;
in vec4 vColor;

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
uniform sampler2D uSpecularStrengthTexture;  // KHR_materials_specular: A = strength
uniform sampler2D uSpecularColorTexture;     // KHR_materials_specular: RGB, sRGB
uniform ivec2 uHasSpecularTexture;           // strength, colour
uniform float uSpecularStrength;             // KHR_materials_specular specularFactor (1 when absent)
uniform vec3 uSpecularColorFactor;           // KHR_materials_specular specularColorFactor
// Per slot (0 base colour, 1 metallic-roughness or specular-glossiness, 2 normal,
// 3 occlusion, 4 emissive, 5 specular strength, 6 specular colour): the UV set and the
// KHR_texture_transform map.
uniform int uUvSet[7];
uniform mat3 uUvTransform[7];
uniform int uUnlit;
uniform float uDielectricF0;  // ((ior - 1) / (ior + 1))^2 (KHR_materials_ior; 0.04 at ior 1.5)
uniform int uSpecularGlossiness;  // 1: metallic-roughness slot holds specular (sRGB) and glossiness (A)
uniform vec3 uSpecularFactor;
uniform float uGlossinessFactor;

uniform samplerCube uSpecularA;
uniform samplerCube uSpecularB;
uniform samplerCube uMirrorA;  // the radiance cubes: roughness 0 (specularRead.glsl)
uniform samplerCube uMirrorB;
// The diffuse source is a compile-time choice (DIFFUSE_FROM_CUBE, objectRenderer.ts), so
// only its two textures take units: the material textures need the others.
#if DIFFUSE_FROM_CUBE
uniform samplerCube uIrradianceA;  // irradiance / pi cubes
uniform samplerCube uIrradianceB;
#else
uniform sampler2D uSh9A;  // 9 x 6 per-face rows, solid-angle sums in alpha
uniform sampler2D uSh9B;
#endif
uniform vec2 uRadianceScale;  // multiplies lighting A and B (units of each set)
uniform float uSpecularLevels;
uniform float uMixB;
uniform sampler2D uBrdfLut;

uniform int uMultiScatter;          // 1: energy-compensated split-sum (Fdez-Aguera 2019); 0: Karis 2013
uniform float uExposureSeconds;     // the current frame's: radiance -> sensor exposure
uniform sampler2D uForwardResponse; // 1024 x 1, RGB = f per channel: linear exposure [0,1] -> pixel value

out vec4 outColor;

#if !DIFFUSE_FROM_CUBE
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
#endif

vec2 slotUv(int slot) {
  vec2 uv = uUvSet[slot] == 1 ? vTexcoord1 : vTexcoord;
  return (uUvTransform[slot] * vec3(uv, 1.0)).xy;
}

// The sRGB transfer (IEC 61966-2-1): unlit colours go to the display as they are.
vec3 srgbEncode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  vec4 base = uBaseColorFactor * vColor;
  if (uHasTexture.x != 0) base *= texture(uBaseColorTexture, slotUv(0));
  if (uAlphaMode == ALPHA_MODE_MASK && base.a < uAlphaCutoff) discard;
  if (uUnlit != 0) {
    outColor = vec4(srgbEncode(base.rgb), uAlphaMode == ALPHA_MODE_BLEND ? base.a : 1.0);
    return;
  }
  float metallic = uMetallicFactor;
  float perceptualRoughness = uRoughnessFactor;
  vec3 specularColour = uSpecularFactor;
  if (uSpecularGlossiness != 0) {
    // KHR_materials_pbrSpecularGlossiness: roughness = 1 - glossiness.
    vec4 sg = uHasTexture.y != 0 ? texture(uMetallicRoughnessTexture, slotUv(1)) : vec4(1.0);
    specularColour *= sg.rgb;
    perceptualRoughness = 1.0 - uGlossinessFactor * sg.a;
  } else if (uHasTexture.y != 0) {
    vec4 mr = texture(uMetallicRoughnessTexture, slotUv(1));
    perceptualRoughness *= mr.g;
    metallic *= mr.b;
  }
  perceptualRoughness = clamp(perceptualRoughness, 0.03, 1.0);
  vec3 n = normalize(vNormal);
  if (!gl_FrontFacing) n = -n;
  if (uHasTexture.z != 0) {
    vec3 t = normalize(vTangent.xyz - n * dot(n, vTangent.xyz));
    vec3 b = cross(n, t) * vTangent.w;
    vec3 tn = texture(uNormalTexture, slotUv(2)).xyz * 2.0 - 1.0;
    tn.xy *= uNormalScale;
    n = normalize(mat3(t, b, n) * tn);
  }
  float ao = uHasTexture.w != 0 ? mix(1.0, texture(uOcclusionTexture, slotUv(3)).r, uOcclusionStrength) : 1.0;
  vec3 v = normalize(uCameraPosition - vWorldPosition);
  float NoV = clamp(dot(n, v), 1e-4, 1.0);
  vec3 r = reflect(-v, n);
  // KHR_materials_specular: a dielectric's F0 tinted and scaled, its F90 scaled (both 1
  // when absent); metals keep F0 = base colour, F90 = 1 (the extension's equations).
  float strength = uSpecularStrength * (uHasSpecularTexture.x != 0 ? texture(uSpecularStrengthTexture, slotUv(5)).a : 1.0);
  vec3 tint = uSpecularColorFactor * (uHasSpecularTexture.y != 0 ? texture(uSpecularColorTexture, slotUv(6)).rgb : vec3(1.0));
  vec3 f0 = mix(min(vec3(uDielectricF0) * tint, vec3(1.0)) * strength, base.rgb, metallic);
  float f90 = mix(strength, 1.0, metallic);
  vec3 diffuseColour = base.rgb * (1.0 - metallic);
  if (uSpecularGlossiness != 0) {
    // The extension's c_diff = diffuse (1 - max(specular)), F0 = specular.
    f0 = specularColour;
    f90 = 1.0;
    diffuseColour = base.rgb * (1.0 - max(max(specularColour.r, specularColour.g), specularColour.b));
  }
  vec2 ab = texture(uBrdfLut, vec2(NoV, perceptualRoughness)).rg;
  vec3 specA = readSpecular(uMirrorA, uSpecularA, uSpecularLevels, r, perceptualRoughness) * uRadianceScale.x;
  vec3 specB = readSpecular(uMirrorB, uSpecularB, uSpecularLevels, r, perceptualRoughness) * uRadianceScale.y;
#if DIFFUSE_FROM_CUBE
  vec3 irrA = PI * texture(uIrradianceA, n).rgb * uRadianceScale.x;
  vec3 irrB = PI * texture(uIrradianceB, n).rgb * uRadianceScale.y;
#else
  vec3 irrA = irradiance(uSh9A, n) * uRadianceScale.x;
  vec3 irrB = irradiance(uSh9B, n) * uRadianceScale.y;
#endif
  vec3 prefiltered = mix(specA, specB, uMixB);
  vec3 irr = mix(irrA, irrB, uMixB) / PI;
  vec3 specular;
  vec3 diffuse;
  if (uMultiScatter != 0) {
    // Fdez-Aguera 2019, "A Multiple-Scattering Microfacet Model for Real-Time Image-based
    // Lighting": single scattering loses energy on rough surfaces (a white rough metal
    // sphere in a uniform room darkens); add the lost part back with the average Fresnel.
    vec3 fssEss = f0 * ab.x + f90 * ab.y;
    float ess = ab.x + ab.y;
    float ems = 1.0 - ess;
    vec3 fAvg = f0 + (1.0 - f0) / 21.0;
    vec3 fmsEms = ems * fssEss * fAvg / (1.0 - fAvg * ems);
    vec3 kd = diffuseColour * (1.0 - fssEss - fmsEms);
    specular = fssEss * prefiltered + fmsEms * irr;
    diffuse = kd * irr;
  } else {
    specular = prefiltered * (f0 * ab.x + f90 * ab.y);
    diffuse = diffuseColour * irr;
  }
  vec3 emissive = uEmissiveFactor;
  if (uHasEmissiveTexture != 0) emissive *= texture(uEmissiveTexture, slotUv(4)).rgb;
  // Emissive 1 shows as full scale whatever the exposure (a lamp reads as white).
  vec3 radiance = (diffuse + specular) * ao + emissive / uExposureSeconds;
  // Camera output transform: exposure, saturation, the camera's response.
  vec3 x = clamp(radiance * uExposureSeconds, 0.0, 1.0);
  vec3 y = vec3(texture(uForwardResponse, vec2(x.r * (1023.0 / 1024.0) + 0.5 / 1024.0, 0.5)).r,
                texture(uForwardResponse, vec2(x.g * (1023.0 / 1024.0) + 0.5 / 1024.0, 0.5)).g,
                texture(uForwardResponse, vec2(x.b * (1023.0 / 1024.0) + 0.5 / 1024.0, 0.5)).b);
  outColor = vec4(y, uAlphaMode == ALPHA_MODE_BLEND ? base.a : 1.0);
}
