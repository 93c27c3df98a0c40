// Perceptual roughness <-> mip level of the prefiltered specular cube, one mapping for the
// prefilter (which roughness each level holds), shading (which level a material reads;
// shaders/chunks/ggx.glsl's specularLod, checked against this in e2e/constants.spec.ts),
// the tests' reference roughness, the bench and the eval.
//
// Levels are spaced uniformly in m = r (2 - r) (Filament's perceptualRoughnessToLod, also
// the r (2 - r) of three.js's roughnessToMip at low roughness): dense where the GGX lobe
// narrows fast. With 6 levels they sit at r = 0, 0.106, 0.225, 0.368, 0.553, 1 instead of
// linear 0, 0.2, .., 1 (whose r = 0.1 and 0.3 read halfway between two unlike lobes).

/** Fractional mip level at which shading reads perceptual roughness r (0 .. levels - 1). */
export function specularLod(r: number, levels: number): number {
  const c = Math.min(Math.max(r, 0), 1);
  return (levels - 1) * c * (2 - c);
}

/** Perceptual roughness that mip `level` of `levels` is prefiltered at (the inverse of specularLod). */
export function levelRoughness(level: number, levels: number): number {
  if (levels <= 1) return 0;
  const m = Math.min(Math.max(level / (levels - 1), 0), 1);
  return 1 - Math.sqrt(1 - m);
}
