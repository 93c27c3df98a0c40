// Perceptual roughness <-> where the prefiltered specular light is stored, one mapping for
// the prefilter (which roughness each level holds), shading (where a material reads;
// shaders/chunks/specularRead.glsl, checked against this in e2e/constants.spec.ts), the
// tests' reference roughness, the bench and the eval.
//
// The roughness nodes are spaced uniformly in m = r (2 - r) (Filament's
// perceptualRoughnessToLod, also the r (2 - r) of three.js's roughnessToMip at low
// roughness), dense where the GGX lobe narrows fast. Node 0 (the mirror, r = 0) is the
// radiance cube itself, at full resolution; node k >= 1 is mip k - 1 of the specular
// cube. So the first blurred lobe is stored at the cube's full size, not at half of it:
// with 6 specular levels the nodes are r = 0, 0.087, 0.184, 0.29, 0.42, 0.59, 1 at
// 128, 128, 64, 32, 16, 8 and 4 px for a 128-px cube, each lobe about 1-2.5 texels wide.
// (The first version kept the mirror as mip 0 and spaced levels linearly, r = 0, 0.2, ..:
// r = 0.1 then read halfway between a mirror and a lobe stored at half resolution.)

/**
 * Position u at which shading reads perceptual roughness r, in [-1, levels - 1]: u >= 0 is
 * a (fractional) mip of the specular cube; u in [-1, 0) mixes the mirror (the radiance
 * cube) with mip 0 by u + 1.
 */
export function specularLod(r: number, levels: number): number {
  const c = Math.min(Math.max(r, 0), 1);
  return levels * c * (2 - c) - 1;
}

/** Perceptual roughness that mip `level` of a `levels`-mip specular cube is prefiltered at (the inverse of specularLod). */
export function levelRoughness(level: number, levels: number): number {
  const m = Math.min(Math.max((level + 1) / levels, 0), 1);
  return 1 - Math.sqrt(1 - m);
}
