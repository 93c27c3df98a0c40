// Equirectangular HDR panoramas (Radiance .hdr, RGBE) and the direction <-> pixel
// mapping every part of lumicap uses for them.
//
// Mapping (row 0 at the top): longitude 0 looks down -Z and grows towards +X,
//   u = atan2(d.x, -d.z) / 2pi + 1/2,   v = acos(d.y) / pi   (v = 0 is straight up).
// Pixel centres sit at ((i + 1/2) / W, (j + 1/2) / H); sampling is bilinear, wrapping
// in u and clamping in v. shaders/chunks/equirect.glsl implements the same.
//
// Decoding uses three.js's HDRLoader (well kept, handles run-length RGBE).
import { FloatType } from 'three';
import { HDRLoader } from 'three/examples/jsm/loaders/HDRLoader.js';

export interface Panorama {
  width: number;
  height: number;
  /** Linear radiance RGBA, float32, row 0 at the top. */
  rgba: Float32Array;
}

export function decodeHdr(bytes: Uint8Array): Panorama {
  const loader = new HDRLoader();
  loader.setDataType(FloatType);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  let parsed: { width: number; height: number; data: ArrayLike<number> };
  try {
    parsed = loader.parse(buffer) as unknown as typeof parsed;
  } catch (e) {
    throw new Error(`not a readable Radiance .hdr image: ${(e as Error).message}`);
  }
  if (!(parsed.data instanceof Float32Array) || parsed.data.length !== parsed.width * parsed.height * 4) {
    throw new Error('HDR decoder returned an unexpected pixel layout');
  }
  return { width: parsed.width, height: parsed.height, rgba: parsed.data };
}

/** Continuous pixel coordinates (x right, y down, pixel centres at +0.5) of a unit direction. */
export function equirectPixel(p: Panorama, dx: number, dy: number, dz: number): [number, number] {
  const u = Math.atan2(dx, -dz) / (2 * Math.PI) + 0.5;
  const v = Math.acos(Math.min(1, Math.max(-1, dy))) / Math.PI;
  return [u * p.width, v * p.height];
}

/** Bilinear radiance at a unit direction, written into out[0..2]. */
export function sampleEquirect(p: Panorama, dx: number, dy: number, dz: number, out: Float32Array | number[]): void {
  const [px, py] = equirectPixel(p, dx, dy, dz);
  const fx = px - 0.5;
  const fy = py - 0.5;
  const x0 = Math.floor(fx);
  const y0 = Math.floor(fy);
  const tx = fx - x0;
  const ty = fy - y0;
  const W = p.width;
  const H = p.height;
  const xa = ((x0 % W) + W) % W;
  const xb = (xa + 1) % W;
  const ya = Math.min(Math.max(y0, 0), H - 1);
  const yb = Math.min(Math.max(y0 + 1, 0), H - 1);
  const d = p.rgba;
  for (let c = 0; c < 3; c++) {
    const a = d[(ya * W + xa) * 4 + c]! * (1 - tx) + d[(ya * W + xb) * 4 + c]! * tx;
    const b = d[(yb * W + xa) * 4 + c]! * (1 - tx) + d[(yb * W + xb) * 4 + c]! * tx;
    out[c] = a * (1 - ty) + b * ty;
  }
}

/**
 * The panorama's mean radiance over the sphere (RGB): every pixel weighted by its exact
 * solid angle, (2 pi / W) (cos(theta_top) - cos(theta_bottom)) with theta from the zenith.
 */
export function panoramaMeanRadiance(p: Panorama): [number, number, number] {
  const sum = [0, 0, 0];
  for (let y = 0; y < p.height; y++) {
    const omega = ((2 * Math.PI) / p.width) * (Math.cos((Math.PI * y) / p.height) - Math.cos((Math.PI * (y + 1)) / p.height));
    for (let x = 0; x < p.width; x++) for (let c = 0; c < 3; c++) sum[c] = sum[c]! + p.rgba[(y * p.width + x) * 4 + c]! * omega;
  }
  return [sum[0]! / (4 * Math.PI), sum[1]! / (4 * Math.PI), sum[2]! / (4 * Math.PI)];
}

export { luminance } from './luminance';
