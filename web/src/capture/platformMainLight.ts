// The platform's main light (WebXR light estimation: primaryLightDirection and
// primaryLightIntensity) as a second estimate beside the capture's own (beyond the
// thesis). The camera's pixels decide where they can; the platform adds only what the
// session never showed the camera:
//   - 'measured': the capture modelled a clipped source within MEASURED_SOURCE_DEG of the
//     platform's direction (clippedSources.ts: from the pixels): that estimate stands, and
//     the angle between the two is reported;
//   - 'seen': the map has data around the direction (mean effective coverage at least
//     SEEN_COVERAGE within SEEN_RADIUS_DEG): the camera looked there and the data holds
//     what it saw (an unclipped lamp is in the data already; a region clipped without an
//     aureole keeps its clip level, a lower bound, as clippedSources.ts says);
//   - 'added': the direction is unseen: a disc of irradiance E = k * I is written there,
//     k the capture's scale of the platform's estimate (fillPriorSolve.frag: the weighted
//     ratio of the data to the platform's SH or cube over covered texels, per channel).
//     I is taken as the irradiance the light gives a surface facing it, in the units of
//     the SH radiance, as WebXR's users apply it (three.js XREstimatedLight: a
//     directional light of that intensity beside the SH probe); the spec names no unit.
//     The disc: the texels whose centres lie within PLATFORM_LIGHT_RADIUS_DEG (a
//     directional light: the sun's 0.53-degree disc), else the nearest texel, grown to
//     the fewest nearest texels that keep every texel within half-float range; radiance
//     E / (their solid angle), so the sum of L omega is E exactly. Written with coverage 0
//     (an estimate, not data): no fill spreads it, and the next build decides again.
// The written disc is compact, so the IBL shades it as a light (ibl/compactSources).
import { texelDirection, texelSolidAngle } from '../common/cubeMath';
import { type Vec3, dot, normalize } from '../common/vec';

/** The platform's main light, in the capture's space. */
export interface PlatformMainLight {
  /** Unit direction towards the light (capture space: rotated from XRLightProbe.probeSpace). */
  directionToLight: Vec3;
  /** RGB irradiance on a surface facing the light, in the platform's SH units (WebXR primaryLightIntensity). */
  intensity: Vec3;
}

/** A directional light's disc: the sun's angular radius, degrees. */
export const PLATFORM_LIGHT_RADIUS_DEG = 0.27;
/** A source the capture modelled this close to the platform's direction is the same light (degrees). */
export const MEASURED_SOURCE_DEG = 10;
/** Around the platform's direction: the cap in which the map's coverage says whether the camera looked there (degrees). */
export const SEEN_RADIUS_DEG = 5;
/** Mean effective coverage in that cap from which the data stands. */
export const SEEN_COVERAGE = 0.5;
/** The largest radiance a disc texel is given (half floats hold at most 65504; the clipped sources' limit). */
export const MAX_LIGHT_TEXEL_RADIANCE = 60000;

export type MainLightOutcome =
  | { kind: 'none'; reason: string }
  | { kind: 'measured'; angleDeg: number }
  | { kind: 'seen'; coverage: number }
  | { kind: 'added'; irradiance: Vec3; texels: Uint32Array; rgb: Float32Array; solidAngle: number };

const DEG = Math.PI / 180;

/**
 * Where the platform's main light goes in a probe's map (see the file's comment).
 * `faces`: the extracted map's six faces, RGBA (A = effective coverage), face-major as
 * read back; `scale`: k per channel, or null when the platform's estimate is not the
 * prior (then nothing is added: no scale to bring the light to); `modelled`: directions
 * of the sources the capture modelled from its pixels. `texels` index face-major,
 * row-major as clippedSources.ts does; `rgb` is each texel's new radiance (the map's
 * value plus the disc's).
 */
export function placePlatformMainLight(
  faces: readonly Float32Array[],
  faceSize: number,
  light: PlatformMainLight,
  scale: Vec3 | null,
  modelled: readonly Vec3[],
): MainLightOutcome {
  const I = light.intensity;
  if (!(I[0] > 0 || I[1] > 0 || I[2] > 0)) return { kind: 'none', reason: 'the platform gives no main light (intensity 0)' };
  if (scale === null || !scale.every((k) => Number.isFinite(k) && k > 0)) return { kind: 'none', reason: "no capture scale for the platform's estimate (its estimate is not the prior)" };
  const d = normalize(light.directionToLight);
  let nearest = -1;
  for (const m of modelled) {
    const a = Math.acos(Math.min(1, Math.max(-1, dot(normalize(m), d)))) / DEG;
    if (a <= MEASURED_SOURCE_DEG && (nearest < 0 || a < nearest)) nearest = a;
  }
  if (nearest >= 0) return { kind: 'measured', angleDeg: nearest };

  const n = faceSize;
  const cosSeen = Math.cos(SEEN_RADIUS_DEG * DEG);
  const cosDisc = Math.cos(PLATFORM_LIGHT_RADIUS_DEG * DEG);
  // The cap's texels by angle, for the coverage and the disc.
  const cap: Array<{ k: number; cos: number; omega: number }> = [];
  let coveredOmega = 0;
  let capOmega = 0;
  for (let f = 0; f < 6; f++) {
    const face = faces[f]!;
    for (let j = 0; j < n; j++) {
      for (let i = 0; i < n; i++) {
        const c = dot(texelDirection(f, i, j, n), d);
        if (c < cosSeen) continue;
        const omega = texelSolidAngle(i, j, n);
        const t = j * n + i;
        capOmega += omega;
        coveredOmega += omega * Math.min(1, Math.max(0, face[t * 4 + 3]!));
        cap.push({ k: f * n * n + t, cos: c, omega });
      }
    }
  }
  const coverage = capOmega > 0 ? coveredOmega / capOmega : 0;
  if (coverage >= SEEN_COVERAGE) return { kind: 'seen', coverage };

  const E: Vec3 = [scale[0] * I[0], scale[1] * I[1], scale[2] * I[2]];
  const peak = Math.max(E[0], E[1], E[2]);
  cap.sort((a, b) => b.cos - a.cos);
  let count = 0;
  let omega = 0;
  // Every texel centre within the disc (at least the nearest), then more until the radiance fits.
  while (count < cap.length && (count === 0 || cap[count]!.cos >= cosDisc || peak / omega > MAX_LIGHT_TEXEL_RADIANCE)) omega += cap[count++]!.omega;
  const texels = new Uint32Array(count);
  const rgb = new Float32Array(3 * count);
  for (let q = 0; q < count; q++) {
    const k = cap[q]!.k;
    const face = faces[Math.floor(k / (n * n))]!;
    const t = k % (n * n);
    texels[q] = k;
    for (let c = 0; c < 3; c++) rgb[q * 3 + c] = Math.max(0, face[t * 4 + c]!) + E[c]! / omega;
  }
  return { kind: 'added', irradiance: E, texels, rgb, solidAngle: omega };
}

/** The outcome in a few words, for the overlay. */
export function describeMainLight(o: MainLightOutcome | null): string {
  if (o === null) return "platform's main light: none given";
  switch (o.kind) {
    case 'none':
      return `platform's main light: not used (${o.reason})`;
    case 'measured':
      return `platform's main light: the capture's own estimate stands (${o.angleDeg.toFixed(1)} deg apart)`;
    case 'seen':
      return `platform's main light: its direction was seen (coverage ${o.coverage.toFixed(2)}); the data stands`;
    case 'added':
      return `platform's main light: added where the camera has not looked (${o.texels.length} texels)`;
  }
}
