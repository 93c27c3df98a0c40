// Compact sources on the CPU, the slow obviously-correct reference for the GPU passes
// (shaders/passes/compactSource*.frag), with the rules of common/compactSources.ts: the
// threshold over the cube's mean luminance, each tile's excess (power, weight,
// weighted direction), the compact tiles brightest first, and the residual.
import { COMPACT_SOURCE_COUNT, COMPACT_SOURCE_MAX_SPREAD_TEXELS, COMPACT_SOURCE_THRESHOLD_OVER_MEAN, COMPACT_SOURCE_TILES, shadingSpread } from '../../common/compactSources';
import { faceSolidAngles, texelDirection } from '../../common/cubeMath';
import { luminance } from '../../common/luminance';

export interface ReferenceLight {
  /** Radiance x sr, RGB. */
  power: [number, number, number];
  direction: [number, number, number];
  /** Shading spread, radians: the rms angle about the direction over texel centres plus the bilinear footprint (shadingSpread). */
  spread: number;
  tile: number;
  /** Luminance excess x sr: the rank. */
  weight: number;
}

export interface CompactSourcesResult {
  threshold: number;
  lights: ReferenceLight[];
  /** Level 0 less the lights' excess (six RGBA faces). */
  residual: Float32Array[];
}

export function compactSourcesReference(faces: readonly Float32Array[], size: number): CompactSourcesResult {
  const omega = faceSolidAngles(size);
  let energy = 0;
  for (const f of faces) for (let t = 0; t < size * size; t++) energy += luminance(f[4 * t]!, f[4 * t + 1]!, f[4 * t + 2]!) * omega[t]!;
  const threshold = (COMPACT_SOURCE_THRESHOLD_OVER_MEAN * energy) / (4 * Math.PI);
  const ts = size / COMPACT_SOURCE_TILES;
  const tileOf = (f: number, i: number, j: number) => Math.floor(j / ts) * 6 * COMPACT_SOURCE_TILES + f * COMPACT_SOURCE_TILES + Math.floor(i / ts);
  const tiles = new Map<number, { power: number[]; weight: number; moment: number[] }>();
  for (let f = 0; f < 6; f++) {
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        const k = (j * size + i) * 4;
        const c = faces[f]!;
        const lum = luminance(c[k]!, c[k + 1]!, c[k + 2]!);
        if (lum <= threshold) continue;
        const o = omega[j * size + i]!;
        const t = tiles.get(tileOf(f, i, j)) ?? { power: [0, 0, 0], weight: 0, moment: [0, 0, 0] };
        const d = texelDirection(f, i, j, size);
        for (let q = 0; q < 3; q++) {
          t.power[q]! += c[k + q]! * (1 - threshold / lum) * o;
          t.moment[q]! += d[q]! * (lum - threshold) * o;
        }
        t.weight += (lum - threshold) * o;
        tiles.set(tileOf(f, i, j), t);
      }
    }
  }
  const maxSpread = (COMPACT_SOURCE_MAX_SPREAD_TEXELS * 2) / size;
  const lights: ReferenceLight[] = [];
  for (const [tile, t] of tiles) {
    const m = Math.hypot(t.moment[0]!, t.moment[1]!, t.moment[2]!);
    const spread = Math.sqrt(Math.max(0, 2 * (1 - m / t.weight)));
    if (spread > maxSpread) continue;
    const direction: [number, number, number] = [t.moment[0]! / m, t.moment[1]! / m, t.moment[2]! / m];
    lights.push({ power: [t.power[0]!, t.power[1]!, t.power[2]!], direction, spread: shadingSpread(spread, direction, size), tile, weight: t.weight });
  }
  lights.sort((a, b) => b.weight - a.weight || a.tile - b.tile);
  lights.length = Math.min(lights.length, COMPACT_SOURCE_COUNT);
  const chosen = new Set(lights.map((l) => l.tile));
  const residual = faces.map((c, f) => {
    const r = c.slice();
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        const k = (j * size + i) * 4;
        const lum = luminance(c[k]!, c[k + 1]!, c[k + 2]!);
        if (lum > threshold && chosen.has(tileOf(f, i, j))) for (let q = 0; q < 3; q++) r[k + q] = (c[k + q]! * threshold) / lum;
      }
    }
    return r;
  });
  return { threshold, lights, residual };
}
