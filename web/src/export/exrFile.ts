// OpenEXR (half float, ZIP) through three.js's EXRExporter: a well-kept writer that
// three.js's EXRLoader, OpenEXR and every compositor read. RGBA: alpha is the probe's
// coverage. Precision: binary16 rounded to nearest (relative error at most 2^-11 for
// values from 6.1e-5 to 65504; lumicap's maps are RGBA16F already, so only the
// panorama's resampling adds rounding).
import { DataTexture, HalfFloatType, RGBAFormat } from 'three';
import { EXRExporter, ZIP_COMPRESSION } from 'three/examples/jsm/exporters/EXRExporter.js';
import { toHalves } from '../common/half';
import { flipRows } from './equirect';

/** An EXR file of linear RGBA float pixels, row 0 at the top. */
export async function encodeExr(rgba: Float32Array, width: number, height: number): Promise<Uint8Array> {
  if (rgba.length !== width * height * 4) throw new Error(`expected ${width} x ${height} RGBA pixels`);
  // three.js's data textures keep row 0 at the bottom; the exporter writes the top first.
  // Halves rounded here (common/half.ts): the exporter's own conversion truncates.
  const texture = new DataTexture(toHalves(flipRows(rgba, width, height)), width, height, RGBAFormat, HalfFloatType);
  try {
    return await new EXRExporter().parse(texture, { type: HalfFloatType, compression: ZIP_COMPRESSION });
  } finally {
    texture.dispose();
  }
}
