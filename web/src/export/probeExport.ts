// A probe's lighting as files other tools read:
//   probe-<id>.hdr   equirectangular Radiance RGBE, 4N x 2N (three.js's panorama convention,
//                    equirect.ts): for HDRLoader, model-viewer's environment-image, Blender;
//   probe-<id>.exr   the same panorama, OpenEXR half RGBA, alpha = data coverage;
//   probe-<id>.ktx2  an RGBA16F cube: level 0 the radiance (the mirror, alpha = data coverage),
//                    level l >= 1 the GGX-prefiltered specular cube of that size, its
//                    roughness per level in the key/value data ("lumicap.roughness");
//   probe-<id>.json  the sidecar: units and exposure scale, coverage, roughness per level,
//                    where the probe is, and the radiance's SH9 (three.js LightProbe, diffuse).
// A session's probes go into one zip (fflate) with an index, session.json.
import { zipSync } from 'fflate';
import { projectSh9 } from '../common/sh9';
import { cubeToEquirect } from './equirect';
import { encodeExr } from './exrFile';
import { type CubeLevel, encodeKtx2Cube } from './ktx2Cube';
import type { ExposureScale, ProbeSnapshot } from './probeSnapshot';
import { encodeRadianceHdr } from './radianceHdr';

export const EXPORT_FORMAT_VERSION = 1;

export type ExportFormat = 'hdr' | 'exr' | 'ktx2';

export const EXPORT_FORMATS: readonly ExportFormat[] = ['hdr', 'exr', 'ktx2'];

const UNITS: Record<ExposureScale, string> = {
  measured: 'linear camera units: a value v is a linear pixel of v x exposure seconds x ISO/100 (the frames carried exposure times)',
  estimated: 'relative radiance: exposures solved from the pixels, one scale for the whole session (a value v is a linear pixel of v x the relative exposure)',
  unit: 'relative radiance: every frame counted at exposure 1 (a value v is the linear pixel value)',
};

/** The KTX2 cube's levels: the mirror, then the specular mips whose sizes continue the chain. */
export function ktx2Levels(s: ProbeSnapshot): { levels: CubeLevel[]; roughness: number[] } {
  const levels: CubeLevel[] = [{ size: s.faceSize, faces: s.radiance }];
  const roughness = [0];
  for (let l = 1; ; l++) {
    const size = s.faceSize >> l;
    const k = s.specular.findIndex((m) => m.size === size);
    if (size < 1 || k < 0) break;
    levels.push(s.specular[k]!);
    roughness.push(s.specularRoughness[k]!);
  }
  return { levels, roughness };
}

export interface ProbeSidecar {
  lumicapExport: number;
  probe: number;
  centreMetres: [number, number, number];
  builds: number;
  units: string;
  exposureScale: ExposureScale;
  lastFrameExposureSeconds: number;
  seenFraction: number;
  meanCoverage: number;
  coverage: string;
  panorama: { width: number; height: number; convention: string };
  ktx2: { faceSize: number; levels: number; roughnessPerLevel: number[] };
  precision: Record<ExportFormat, string>;
  /** The radiance (the map as exported, sources included) projected onto SH9. */
  sh9: { convention: string; coefficients: number[] };
}

/** The sidecar's SH9 per snapshot: the projection visits every texel, and a probe's files ask more than once. */
const sh9Of = new WeakMap<ProbeSnapshot, number[]>();

export function sidecarOf(s: ProbeSnapshot): ProbeSidecar {
  const { roughness } = ktx2Levels(s);
  let sh9 = sh9Of.get(s);
  if (!sh9) sh9Of.set(s, (sh9 = projectSh9(s.radiance, s.faceSize).flat()));
  return {
    lumicapExport: EXPORT_FORMAT_VERSION,
    probe: s.probe,
    centreMetres: s.centreMetres,
    builds: s.builds,
    units: UNITS[s.exposure.scale],
    exposureScale: s.exposure.scale,
    lastFrameExposureSeconds: s.exposure.lastFrameSeconds,
    seenFraction: s.seenFraction,
    meanCoverage: s.meanCoverage,
    coverage: 'alpha of the .exr and of the .ktx2 level 0: the share of each texel that is captured data (0: filled from its surroundings)',
    panorama: { width: 4 * s.faceSize, height: 2 * s.faceSize, convention: 'three.js equirectUv: u = atan2(z, x) / 2pi + 1/2, v = asin(y) / pi + 1/2, first row up' },
    ktx2: { faceSize: s.faceSize, levels: roughness.length, roughnessPerLevel: roughness },
    precision: {
      hdr: 'RGBE: each channel within 2^-8 of the largest channel (8-bit mantissas rounded to nearest, shared exponent; three.js HDRLoader reads 256/255 high, it divides by 255 where Radiance divides by 256)',
      exr: 'half float: relative 2^-11 (from 6.1e-5 to 65504), plus the panorama resampling',
      ktx2: 'half float: the probe texels bit for bit (the maps are RGBA16F)',
    },
    sh9: {
      convention:
        "radiance projected onto the real SH basis over every texel (c_k = sum L Y_k dOmega), 9 coefficients x RGB, coefficient-major (27 floats), order 1, y, z, x, xy, yz, 3z^2 - 1, xz, x^2 - y^2 with three.js SphericalHarmonics3's constants, WebXR axes (y up), the maps' units: three.js new LightProbe(new SphericalHarmonics3().fromArray(coefficients)); irradiance E(n) = sum A_l c_k Y_k(n), A = pi, 2 pi / 3, pi / 4",
      coefficients: sh9,
    },
  };
}

/** One format of one probe's lighting. */
export async function encodeProbe(s: ProbeSnapshot, format: ExportFormat, panorama?: Float32Array): Promise<Uint8Array> {
  const w = 4 * s.faceSize;
  const h = 2 * s.faceSize;
  if (format === 'ktx2') {
    const { levels, roughness } = ktx2Levels(s);
    return encodeKtx2Cube(levels, { 'lumicap.roughness': JSON.stringify(roughness), 'lumicap.sidecar': JSON.stringify(sidecarOf(s)) });
  }
  const pixels = panorama ?? cubeToEquirect(s.radiance, s.faceSize, w, h);
  if (format === 'exr') return encodeExr(pixels, w, h);
  const side = sidecarOf(s);
  return encodeRadianceHdr(pixels, w, h, {
    comments: [`lumicap probe ${s.probe} at (${s.centreMetres.map((v) => v.toFixed(2)).join(', ')}) m, ${s.builds} builds`, `units: ${side.units}`, `data coverage: ${(s.seenFraction * 100).toFixed(1)}% of the sphere seen, mean ${(s.meanCoverage * 100).toFixed(1)}% (the rest filled)`],
  });
}

export interface ExportedFile {
  name: string;
  bytes: Uint8Array;
}

/** Every format of one probe, and its sidecar. */
export async function probeFiles(s: ProbeSnapshot, formats: readonly ExportFormat[] = EXPORT_FORMATS): Promise<ExportedFile[]> {
  const panorama = formats.some((f) => f !== 'ktx2') ? cubeToEquirect(s.radiance, s.faceSize) : undefined;
  const files: ExportedFile[] = [];
  for (const f of formats) files.push({ name: `probe-${s.probe}.${f}`, bytes: await encodeProbe(s, f, panorama) });
  files.push({ name: `probe-${s.probe}.json`, bytes: new TextEncoder().encode(JSON.stringify(sidecarOf(s), null, 2)) });
  return files;
}

/** A session's probes in one zip: each probe's files and session.json (the probes, the session's name). */
export async function sessionZip(sessionName: string, snapshots: readonly ProbeSnapshot[], formats: readonly ExportFormat[] = EXPORT_FORMATS): Promise<Uint8Array> {
  if (snapshots.length === 0) throw new Error('no probe has lighting yet: nothing to export');
  const entries: Record<string, Uint8Array> = {};
  for (const s of snapshots) for (const f of await probeFiles(s, formats)) entries[f.name] = f.bytes;
  const index = { lumicapExport: EXPORT_FORMAT_VERSION, session: sessionName, probes: snapshots.map((s) => ({ probe: s.probe, centreMetres: s.centreMetres, files: [...formats.map((f) => `probe-${s.probe}.${f}`), `probe-${s.probe}.json`] })) };
  entries['session.json'] = new TextEncoder().encode(JSON.stringify(index, null, 2));
  // Already compressed formats (exr ZIP) gain little; level 6 keeps the hdr and ktx2 smaller.
  return zipSync(entries, { level: 6 });
}
