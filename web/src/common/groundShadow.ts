// The object's shadow on the real floor (render/groundShadow.ts), one definition for
// TypeScript and GLSL (the direction table is injected by gpu/shaderConstants.ts).
//
// Differential rendering (Debevec, "Rendering synthetic objects into real scenes", 1998):
// the floor under the object is darkened by the share of its irradiance the object
// blocks, E_unblocked / E, from the same light the object is lit by. The irradiance of an
// up-facing floor point is split into the compact sources (each its own shadow map, at its
// direction) and the rest of the upper hemisphere, in GROUND_SHADOW_DIRECTIONS cells of
// equal solid angle, each cell a shadow map along its centre direction with the weight
// L(centre) cos(theta) dOmega. 32 cells are 11 degrees across (a Fibonacci lattice on the
// hemisphere, equal area per point): the sky's soft contact shadow, not its penumbrae.

/** Directions the residual sky's occlusion is sampled in (one shadow map each). */
export const GROUND_SHADOW_DIRECTIONS = 32;

/** Shadow-map side, texels; the object's bounding sphere fills it (a 0.35 m sphere: 6 mm a texel). */
export const GROUND_SHADOW_MAP_PX = 128;

/** Side of the floor's ratio texture (E_unblocked / E over the floor square), texels. */
export const GROUND_SHADOW_FLOOR_PX = 128;

/** The floor square's half side, in bounding-sphere radii; the outer quarter fades to no shadow (low suns' long shadows are cut there). */
export const GROUND_SHADOW_EXTENT_RADII = 3;

/**
 * The darkening is applied to the camera image as displayed, by alpha blending (live AR:
 * the page cannot touch the camera image, the compositor blends over it): a linear ratio
 * q is a display factor q^(1/2.2), sRGB's mid-tone slope. A camera's own curve per pixel
 * is not applied.
 */
export const GROUND_SHADOW_DISPLAY_GAMMA = 2.2;

/**
 * The cells' centre directions (unit, y up): z_k = 1 - (k + 0.5) / K in cos(theta) (equal
 * solid angle 2 pi / K each), azimuth by the golden angle.
 */
export function groundShadowDirections(count = GROUND_SHADOW_DIRECTIONS): Array<[number, number, number]> {
  const golden = Math.PI * (3 - Math.sqrt(5));
  return Array.from({ length: count }, (_, k) => {
    const y = 1 - (k + 0.5) / count;
    const r = Math.sqrt(1 - y * y);
    const a = golden * k;
    return [r * Math.cos(a), y, r * Math.sin(a)];
  });
}
