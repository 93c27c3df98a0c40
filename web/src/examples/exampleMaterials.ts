// The spheres both example renders draw: the eval's material row (evalScene.ts SPHERES:
// smooth and rough metal, smooth and rough dielectric), linear colour.
import type { PreviewMaterial } from '../lib/lumicap';

export const EXAMPLE_MATERIALS: readonly PreviewMaterial[] = [
  { baseColor: [0.95, 0.93, 0.88], metallic: 1, roughness: 0.2 },
  { baseColor: [0.95, 0.93, 0.88], metallic: 1, roughness: 0.6 },
  { baseColor: [0.8, 0.8, 0.8], metallic: 0, roughness: 0.2 },
  { baseColor: [0.8, 0.8, 0.8], metallic: 0, roughness: 0.6 },
];
