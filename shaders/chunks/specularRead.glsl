// Reading split-sum prefiltered specular light at a perceptual roughness, as every shading
// path does (the object, the bench, the tests): the mapping of web/src/common/specularLod.ts
// (the one definition; e2e/constants.spec.ts checks this copy against it). Node 0, the
// mirror, is the (residual) radiance cube itself; node k >= 1 is mip k - 1 of the specular
// cube; the last mip holds the lobe halfway in spread between the node before and r = 1,
// and the last node, r = 1, is the irradiance / pi cube (the cosine lobe). Needs
// compactSources.glsl included before it (readSpecularLight).
float nodeRoughness(float k, float levels) { return 1.0 - sqrt(1.0 - min(k / levels, 1.0)); }

const float kLobeSpread[LOBE_SPREAD_SAMPLES] = LOBE_SPREAD_TABLE;

float lobeSpread(float r) {
  float x = clamp(r, 0.0, 1.0) * float(LOBE_SPREAD_SAMPLES - 1);
  int i = min(int(floor(x)), LOBE_SPREAD_SAMPLES - 2);
  return mix(kLobeSpread[i], kLobeSpread[i + 1], x - float(i));
}

float nodeSpread(float k, float levels) {
  if (k < levels) return lobeSpread(nodeRoughness(k, levels));
  float one = lobeSpread(1.0);
  return k == levels ? 0.5 * (lobeSpread(nodeRoughness(levels - 1.0, levels)) + one) : one;
}

float specularLod(float perceptualRoughness, float levels) {
  float r = clamp(perceptualRoughness, 0.0, 1.0);
  float spread = lobeSpread(r);
  float k = min(floor(levels * r * (2.0 - r)), levels - 1.0);
  if (k == levels - 1.0 && spread >= nodeSpread(levels, levels)) k = levels;
  float v0 = nodeSpread(k, levels);
  float v1 = nodeSpread(k + 1.0, levels);
  return k + (spread - v0) / (v1 - v0) - 1.0;
}

// Specular light as shading reads it: the residual's prefilter plus the compact sources
// taken out of it (compactSources.glsl), at the roughness asked for. Past the last mip the
// residual's r = 1 node is `residualIrradianceOverPi`, the residual's irradiance / pi at
// dir (the irradiance cube read there). A value, not a sampler, so a shading path may give
// its diffuse source's (pbrObject.frag's SH9 path has no unit for the cube).
vec3 readSpecularLight(samplerCube mirror, samplerCube specular, vec4 lights[2 * COMPACT_SOURCE_COUNT], float levels, vec3 dir, float perceptualRoughness, vec3 residualIrradianceOverPi) {
  float u = specularLod(perceptualRoughness, levels);
  vec3 residual;
  if (u < 0.0) {
    residual = mix(textureLod(mirror, dir, 0.0).rgb, textureLod(specular, dir, 0.0).rgb, u + 1.0);
  } else if (u <= levels - 1.0) {
    residual = textureLod(specular, dir, u).rgb;
  } else {
    residual = mix(textureLod(specular, dir, levels - 1.0).rgb, residualIrradianceOverPi, u - levels + 1.0);
  }
  return residual + compactSourcesSpecular(lights, dir, perceptualRoughness);
}
