// Reading split-sum prefiltered specular light at a perceptual roughness, as every shading
// path does (the object, the bench, the tests): the mapping of web/src/common/specularLod.ts
// (the one definition; e2e/constants.spec.ts checks this copy against it). Node 0, the
// mirror, is the radiance cube itself; node k >= 1 is mip k - 1 of the specular cube.
float specularLod(float perceptualRoughness, float levels) {
  float r = clamp(perceptualRoughness, 0.0, 1.0);
  return levels * r * (2.0 - r) - 1.0;
}

vec3 readSpecular(samplerCube mirror, samplerCube specular, float levels, vec3 dir, float perceptualRoughness) {
  float u = specularLod(perceptualRoughness, levels);
  if (u >= 0.0) return textureLod(specular, dir, u).rgb;
  return mix(textureLod(mirror, dir, 0.0).rgb, textureLod(specular, dir, 0.0).rgb, u + 1.0);
}
