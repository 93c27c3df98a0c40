// Reading split-sum prefiltered specular light at a perceptual roughness, as every shading
// path does (the object, the bench, the tests): the mapping of web/src/common/specularLod.ts
// (the one definition; e2e/constants.spec.ts checks this copy against it). Node 0, the
// mirror, is the (residual) radiance cube itself; node k >= 1 is mip k - 1 of the specular
// cube. Needs compactSources.glsl included before it (readSpecularLight).
float nodeRoughness(float k, float levels) { return 1.0 - sqrt(1.0 - min(k / levels, 1.0)); }

const float kLobeSpread[LOBE_SPREAD_SAMPLES] = LOBE_SPREAD_TABLE;

float lobeSpread(float r) {
  float x = clamp(r, 0.0, 1.0) * float(LOBE_SPREAD_SAMPLES - 1);
  int i = min(int(floor(x)), LOBE_SPREAD_SAMPLES - 2);
  return mix(kLobeSpread[i], kLobeSpread[i + 1], x - float(i));
}

float specularLod(float perceptualRoughness, float levels) {
  float r = clamp(perceptualRoughness, 0.0, 1.0);
  float k = min(floor(levels * r * (2.0 - r)), levels - 1.0);
  float v0 = lobeSpread(nodeRoughness(k, levels));
  float v1 = lobeSpread(nodeRoughness(k + 1.0, levels));
  return k + (lobeSpread(r) - v0) / (v1 - v0) - 1.0;
}

vec3 readSpecular(samplerCube mirror, samplerCube specular, float levels, vec3 dir, float perceptualRoughness) {
  float u = specularLod(perceptualRoughness, levels);
  if (u >= 0.0) return textureLod(specular, dir, u).rgb;
  return mix(textureLod(mirror, dir, 0.0).rgb, textureLod(specular, dir, 0.0).rgb, u + 1.0);
}

// Specular light as shading reads it: the residual's prefilter plus the compact sources
// taken out of it (compactSources.glsl).
vec3 readSpecularLight(samplerCube mirror, samplerCube specular, vec4 lights[2 * COMPACT_SOURCE_COUNT], float levels, vec3 dir, float perceptualRoughness) {
  return readSpecular(mirror, specular, levels, dir, perceptualRoughness) + compactSourcesSpecular(lights, dir, perceptualRoughness);
}
