// How much data taken away from a probe's centre counts (thesis figure 3.4 treats every
// image as taken at the centre). An image d metres from the centre sees a surface D
// metres away off by an angle of about d / D (parallax); taking that error as noise
// whose standard deviation grows with d, inverse-variance weighting gives w ~ 1 / d^2.
// Inside the capture radius r the thesis's own assumption holds: weight 1.

/** Weight of a kept image d metres (horizontally) from its probe's centre: (r / max(r, d))^2. */
export function farFieldWeight(distanceMetres: number, radiusMetres: number): number {
  const d = Math.max(radiusMetres, distanceMetres);
  return d > 0 ? (radiusMetres / d) ** 2 : 1;
}

/** Weight of another probe's map d metres away, relative to the other neighbours: 1 / d^2 (m^-2). */
export function neighbourWeight(distanceMetres: number): number {
  return 1 / Math.max(distanceMetres, 0.01) ** 2;
}

/** Other probes farther than this lend their maps to nobody (metres: a few rooms' worth). */
export const MAX_SHARE_DISTANCE_METRES = 8;
