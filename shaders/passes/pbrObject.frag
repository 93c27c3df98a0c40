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

#include "cubeFace.glsl"
#include "ggx.glsl"
#include "sh9.glsl"
#include "compactSources.glsl"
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
// The material's textures, packed into MATERIAL_TEXTURE_COUNT units (objectRenderer.ts):
// slot k (SLOT_* order) samples uMaterialTexture[uSlotTexture[k]], none when -1. Each
// slot reads its UV set (TEXCOORD_0 or _1) through its KHR_texture_transform map.
uniform sampler2D uMaterialTexture[MATERIAL_TEXTURE_COUNT];  // sRGB ones decode on sampling
uniform int uSlotTexture[SLOT_COUNT];
uniform int uUvSet[SLOT_COUNT];
uniform mat3 uUvTransform[SLOT_COUNT];
uniform float uSpecularStrength;             // KHR_materials_specular specularFactor (1 when absent)
uniform vec3 uSpecularColorFactor;           // KHR_materials_specular specularColorFactor
uniform int uUnlit;
uniform float uDielectricF0;  // ((ior - 1) / (ior + 1))^2 (KHR_materials_ior; 0.04 at ior 1.5)
uniform int uSpecularGlossiness;  // 1: metallic-roughness slot holds specular (sRGB) and glossiness (A)
uniform vec3 uSpecularFactor;
uniform float uGlossinessFactor;
uniform float uClearcoatFactor;            // KHR_materials_clearcoat (0 when absent)
uniform float uClearcoatRoughnessFactor;
uniform float uClearcoatNormalScale;
uniform vec3 uSheenColorFactor;            // KHR_materials_sheen (0 when absent)
uniform float uSheenRoughnessFactor;
uniform float uTransmissionFactor;         // KHR_materials_transmission (0 when absent)
uniform float uThicknessFactor;            // KHR_materials_volume: mesh units, 0 thin-walled
uniform float uAttenuationDistance;        // world units; 0: infinite (no attenuation)
uniform vec3 uAttenuationColor;
uniform float uIor;
uniform vec3 uModelScale;                  // world length of the mesh's unit axes

uniform samplerCube uSpecularA;
uniform samplerCube uSpecularB;
uniform samplerCube uMirrorA;  // the residual radiance cubes: roughness 0 (specularRead.glsl)
uniform samplerCube uMirrorB;
// Each set's compact sources (compactSources.glsl), added to its specular light.
layout(std140) uniform CompactSourcesA { vec4 uSourcesA[2 * COMPACT_SOURCE_COUNT]; };
layout(std140) uniform CompactSourcesB { vec4 uSourcesB[2 * COMPACT_SOURCE_COUNT]; };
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

// Each set's SH9 radiance coefficients, summed over the faces once per fragment (loadSh9).
vec3 gShA[9];
vec3 gShB[9];

void loadSh9() {
  for (int k = 0; k < 9; k++) {
    gShA[k] = shCoefficient(uSh9A, k);
    gShB[k] = shCoefficient(uSh9B, k);
  }
}

// Irradiance / pi at normal d, and the residual's (without the compact sources): SH9 holds
// the whole map, so its residual is that less the sources' cosine lobes (band-limited: a
// sun's SH9 share is a few percent off, hence the clamp).
vec3 irradianceOverPiA(vec3 d) { return max(sh9Irradiance(gShA, d), vec3(0.0)) / PI; }
vec3 irradianceOverPiB(vec3 d) { return max(sh9Irradiance(gShB, d), vec3(0.0)) / PI; }
vec3 residualIrradianceOverPiA(vec3 d) { return max(irradianceOverPiA(d) - compactSourcesIrradianceOverPi(uSourcesA, d), vec3(0.0)); }
vec3 residualIrradianceOverPiB(vec3 d) { return max(irradianceOverPiB(d) - compactSourcesIrradianceOverPi(uSourcesB, d), vec3(0.0)); }
#else
// The cubes hold the residual's irradiance / pi; the sources' cosine lobes are added in
// closed form (exact at every direction, not interpolated between 16-px texels).
vec3 residualIrradianceOverPiA(vec3 d) { return textureLod(uIrradianceA, d, 0.0).rgb; }
vec3 residualIrradianceOverPiB(vec3 d) { return textureLod(uIrradianceB, d, 0.0).rgb; }
vec3 irradianceOverPiA(vec3 d) { return residualIrradianceOverPiA(d) + compactSourcesIrradianceOverPi(uSourcesA, d); }
vec3 irradianceOverPiB(vec3 d) { return residualIrradianceOverPiB(d) + compactSourcesIrradianceOverPi(uSourcesB, d); }
#endif

vec2 slotUv(int slot) {
  vec2 uv = uUvSet[slot] == 1 ? vTexcoord1 : vTexcoord;
  return (uUvTransform[slot] * vec3(uv, 1.0)).xy;
}

bool hasSlot(int slot) { return uSlotTexture[slot] >= 0; }

// A slot's texel, or `none` without a texture. Sampler arrays take constant indices only
// (GLSL ES 3.00, 4.1.7.1): the unit is chosen by a switch on a uniform (uniform control
// flow, so derivatives and mip selection hold).
vec4 slotTexel(int slot, vec4 none) {
  vec2 uv = slotUv(slot);
  switch (uSlotTexture[slot]) {
    case 0: return texture(uMaterialTexture[0], uv);
    case 1: return texture(uMaterialTexture[1], uv);
    case 2: return texture(uMaterialTexture[2], uv);
    case 3: return texture(uMaterialTexture[3], uv);
    case 4: return texture(uMaterialTexture[4], uv);
    case 5: return texture(uMaterialTexture[5], uv);
    case 6: return texture(uMaterialTexture[6], uv);
    case 7: return texture(uMaterialTexture[7], uv);
    default: return none;
  }
}

// The environment BRDF of the split sum (F0 A + F90 B), for the clearcoat layer.
vec3 environmentBrdf(vec2 ab, vec3 f0, float f90) { return f0 * ab.x + f90 * ab.y; }

// Estevez and Kulla 2017, "Production Friendly Microfacet Sheen BRDF": the Charlie sheen
// lobe's directional albedo, as three.js fits it (IBLSheenBRDF).
float sheenAlbedo(float NoV, float roughness) {
  float r2 = roughness * roughness;
  float rInv = 1.0 / (roughness + 0.1);
  float a = -1.9362 + 1.0678 * roughness + 0.4573 * r2 - 0.8469 * rInv;
  float b = -0.6014 + 0.5538 * roughness - 0.4670 * r2 - 0.1255 * rInv;
  return clamp(exp(a * NoV + b), 0.0, 1.0);
}

// The sRGB transfer (IEC 61966-2-1): unlit colours go to the display as they are.
vec3 srgbEncode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
#if !DIFFUSE_FROM_CUBE
  loadSh9();
#endif
  vec4 base = uBaseColorFactor * vColor;
  base *= slotTexel(SLOT_BASE_COLOR, vec4(1.0));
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
    vec4 sg = slotTexel(SLOT_METALLIC_ROUGHNESS, vec4(1.0));
    specularColour *= sg.rgb;
    perceptualRoughness = 1.0 - uGlossinessFactor * sg.a;
  } else if (hasSlot(SLOT_METALLIC_ROUGHNESS)) {
    vec4 mr = slotTexel(SLOT_METALLIC_ROUGHNESS, vec4(1.0));
    perceptualRoughness *= mr.g;
    metallic *= mr.b;
  }
  perceptualRoughness = clamp(perceptualRoughness, 0.03, 1.0);
  vec3 geometricNormal = normalize(vNormal);
  if (!gl_FrontFacing) geometricNormal = -geometricNormal;
  vec3 tangent = normalize(vTangent.xyz - geometricNormal * dot(geometricNormal, vTangent.xyz));
  mat3 tbn = mat3(tangent, cross(geometricNormal, tangent) * vTangent.w, geometricNormal);
  vec3 n = geometricNormal;
  if (hasSlot(SLOT_NORMAL)) {
    vec3 tn = slotTexel(SLOT_NORMAL, vec4(0.5, 0.5, 1.0, 1.0)).xyz * 2.0 - 1.0;
    tn.xy *= uNormalScale;
    n = normalize(tbn * tn);
  }
  float ao = hasSlot(SLOT_OCCLUSION) ? mix(1.0, slotTexel(SLOT_OCCLUSION, vec4(1.0)).r, uOcclusionStrength) : 1.0;
  vec3 v = normalize(uCameraPosition - vWorldPosition);
  float NoV = clamp(dot(n, v), 1e-4, 1.0);
  vec3 r = reflect(-v, n);
  // KHR_materials_specular: a dielectric's F0 tinted and scaled, its F90 scaled (both 1
  // when absent); metals keep F0 = base colour, F90 = 1 (the extension's equations).
  float strength = uSpecularStrength * slotTexel(SLOT_SPECULAR_STRENGTH, vec4(1.0)).a;
  vec3 tint = uSpecularColorFactor * slotTexel(SLOT_SPECULAR_COLOR, vec4(1.0)).rgb;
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
  vec3 specA = readSpecularLight(uMirrorA, uSpecularA, uSourcesA, uSpecularLevels, r, perceptualRoughness, residualIrradianceOverPiA(r)) * uRadianceScale.x;
  vec3 specB = readSpecularLight(uMirrorB, uSpecularB, uSourcesB, uSpecularLevels, r, perceptualRoughness, residualIrradianceOverPiB(r)) * uRadianceScale.y;
  vec3 irrA = PI * irradianceOverPiA(n) * uRadianceScale.x;
  vec3 irrB = PI * irradianceOverPiB(n) * uRadianceScale.y;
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
  // KHR_materials_transmission (+ _volume): light through the surface, from the prefiltered
  // environment rather than a screen-space copy of the scene (what lies behind an AR object
  // is the captured surroundings, which the environment holds). Thin-walled (no volume):
  // straight through. A volume refracts it in, travels `thickness` (three.js's path length),
  // and refracts out through the far side of a sphere (Filament's "solid" refraction
  // model: exit normal normalize(NoR r - n / 2)); only the exit direction matters for a
  // distant environment. Beer-Lambert over the path: attenuationColor^(d / attenuationDistance).
  // Roughness widens with ior as three.js's applyIorToRoughness; tinted by the base colour,
  // minus what the surface reflects (the extension: the transmission BTDF replaces the
  // diffuse lobe).
  float transmission = clamp(uTransmissionFactor * slotTexel(SLOT_TRANSMISSION, vec4(1.0)).r, 0.0, 1.0);
  if (transmission > 0.0) {
    float thickness = uThicknessFactor * slotTexel(SLOT_THICKNESS, vec4(1.0)).g;
    vec3 through = -v;
    vec3 path = vec3(0.0);
    if (thickness > 0.0 && uIor > 0.0) {
      vec3 inside = normalize(refract(-v, n, 1.0 / uIor));  // entering: never total internal reflection
      vec3 exitNormal = normalize(dot(n, inside) * inside - 0.5 * n);
      vec3 exiting = refract(inside, exitNormal, uIor);
      through = dot(exiting, exiting) > 0.0 ? normalize(exiting) : inside;  // total internal reflection: keep the inner ray
      path = inside * thickness * uModelScale;
    }
    float throughRoughness = clamp(perceptualRoughness * clamp(uIor * 2.0 - 2.0, 0.0, 1.0), 0.0, 1.0);
    vec3 throughA = readSpecularLight(uMirrorA, uSpecularA, uSourcesA, uSpecularLevels, through, throughRoughness, residualIrradianceOverPiA(through)) * uRadianceScale.x;
    vec3 throughB = readSpecularLight(uMirrorB, uSpecularB, uSourcesB, uSpecularLevels, through, throughRoughness, residualIrradianceOverPiB(through)) * uRadianceScale.y;
    vec3 attenuation = uAttenuationDistance > 0.0 ? pow(uAttenuationColor, vec3(length(path) / uAttenuationDistance)) : vec3(1.0);
    vec3 reflected = f0 * ab.x + f90 * ab.y;
    vec3 transmitted = (1.0 - reflected) * mix(throughA, throughB, uMixB) * attenuation * diffuseColour;
    diffuse = mix(diffuse, transmitted, transmission);
  }
  vec3 emissive = uEmissiveFactor;
  emissive *= slotTexel(SLOT_EMISSIVE, vec4(1.0)).rgb;
  // KHR_materials_sheen: the Charlie lobe lit by the irradiance (three.js's IBL sheen), the
  // layer below dimmed by the energy the sheen takes (1 - max(colour) albedo).
  vec3 sheenColour = uSheenColorFactor * slotTexel(SLOT_SHEEN_COLOR, vec4(1.0)).rgb;
  float sheenRoughness = clamp(uSheenRoughnessFactor * slotTexel(SLOT_SHEEN_ROUGHNESS, vec4(1.0)).a, 1e-4, 1.0);
  float sheenBrdf = sheenAlbedo(NoV, sheenRoughness);
  float sheenScaling = 1.0 - max(max(sheenColour.r, sheenColour.g), sheenColour.b) * sheenBrdf;
  vec3 sheen = irr * sheenColour * sheenBrdf;
  // Emissive 1 shows as full scale whatever the exposure (a lamp reads as white).
  vec3 radiance = ((diffuse + specular) * sheenScaling + sheen) * ao + emissive / uExposureSeconds;
  // KHR_materials_clearcoat: a dielectric coat (F0 0.04, F90 1) with its own roughness and
  // normal over everything below, emission included (the extension's layering:
  // coated = base (1 - c Fc) + c coat).
  float clearcoat = clamp(uClearcoatFactor * slotTexel(SLOT_CLEARCOAT, vec4(1.0)).r, 0.0, 1.0);
  if (clearcoat > 0.0) {
    float coatRoughness = clamp(uClearcoatRoughnessFactor * slotTexel(SLOT_CLEARCOAT_ROUGHNESS, vec4(1.0)).g, 0.03, 1.0);
    vec3 nc = geometricNormal;
    if (hasSlot(SLOT_CLEARCOAT_NORMAL)) {
      vec3 tn = slotTexel(SLOT_CLEARCOAT_NORMAL, vec4(0.5, 0.5, 1.0, 1.0)).xyz * 2.0 - 1.0;
      tn.xy *= uClearcoatNormalScale;
      nc = normalize(tbn * tn);
    }
    float NoVc = clamp(dot(nc, v), 1e-4, 1.0);
    vec3 rc = reflect(-v, nc);
    vec3 coatA = readSpecularLight(uMirrorA, uSpecularA, uSourcesA, uSpecularLevels, rc, coatRoughness, residualIrradianceOverPiA(rc)) * uRadianceScale.x;
    vec3 coatB = readSpecularLight(uMirrorB, uSpecularB, uSourcesB, uSpecularLevels, rc, coatRoughness, residualIrradianceOverPiB(rc)) * uRadianceScale.y;
    vec2 abc = texture(uBrdfLut, vec2(NoVc, coatRoughness)).rg;
    vec3 coat = mix(coatA, coatB, uMixB) * environmentBrdf(abc, vec3(0.04), 1.0);
    float fc = 0.04 + 0.96 * pow(1.0 - NoVc, 5.0);
    radiance = radiance * (1.0 - clearcoat * fc) + clearcoat * coat * ao;
  }
  // Camera output transform: exposure, saturation, the camera's response.
  vec3 x = clamp(radiance * uExposureSeconds, 0.0, 1.0);
  vec3 y = vec3(texture(uForwardResponse, vec2(x.r * (1023.0 / 1024.0) + 0.5 / 1024.0, 0.5)).r,
                texture(uForwardResponse, vec2(x.g * (1023.0 / 1024.0) + 0.5 / 1024.0, 0.5)).g,
                texture(uForwardResponse, vec2(x.b * (1023.0 / 1024.0) + 0.5 / 1024.0, 0.5)).b);
  outColor = vec4(y, uAlphaMode == ALPHA_MODE_BLEND ? base.a : 1.0);
}
