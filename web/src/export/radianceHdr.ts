// Radiance .hdr (RGBE, Ward 1991; Radiance's "32-bit_rle_rgbe") writer. No well-kept
// JavaScript writer exists (three.js ships the loader, HDRLoader, only), and the format is
// a text header and four bytes per pixel: flat (uncompressed) scanlines, which every
// reader accepts (run-length coding is optional, Radiance's color.c freadscan).
// Precision: one 8-bit mantissa per channel with a shared exponent, rounded to nearest,
// so each channel is within 2^-8 (0.39%) of the pixel's largest channel when read as
// stb_image and OpenCV read it (mantissa / 256 x 2^(e - 128); Radiance adds half a step).
// three.js's HDRLoader divides by 255 instead: it reads every value 256/255 (0.39%) high.

/** RGBE bytes of one pixel (negatives and NaN written as 0). */
export function rgbe(r: number, g: number, b: number, out: Uint8Array, at: number): void {
  const clean = (v: number) => (v > 0 && Number.isFinite(v) ? v : v === Infinity ? 65504 : 0);
  r = clean(r);
  g = clean(g);
  b = clean(b);
  const v = Math.max(r, g, b);
  if (v < 1e-32) {
    out[at] = out[at + 1] = out[at + 2] = out[at + 3] = 0;
    return;
  }
  // v = m 2^e with m in [0.5, 1): the mantissas are channel / 2^e * 256.
  let e = Math.ceil(Math.log2(v));
  if (v / 2 ** e >= 1) e++; // log2 rounding at exact powers of two
  if (Math.round((v / 2 ** e) * 256) > 255) e++; // rounding carried the largest channel over
  const scale = 256 / 2 ** e;
  out[at] = Math.round(r * scale);
  out[at + 1] = Math.round(g * scale);
  out[at + 2] = Math.round(b * scale);
  out[at + 3] = e + 128;
}

export interface HdrHeader {
  /** Free-text lines written as "# ..." comments (what the file holds, its units). */
  comments?: readonly string[];
}

/** A Radiance .hdr file of linear RGB(A) float pixels, row 0 at the top (alpha is dropped). */
export function encodeRadianceHdr(rgba: Float32Array, width: number, height: number, header: HdrHeader = {}): Uint8Array {
  if (rgba.length !== width * height * 4) throw new Error(`expected ${width} x ${height} RGBA pixels`);
  const lines = ['#?RADIANCE', ...(header.comments ?? []).map((c) => `# ${c.replace(/[\r\n]+/g, ' ')}`), 'FORMAT=32-bit_rle_rgbe', '', `-Y ${height} +X ${width}`, ''];
  const text = new TextEncoder().encode(lines.join('\n'));
  const out = new Uint8Array(text.length + width * height * 4);
  out.set(text);
  for (let p = 0; p < width * height; p++) rgbe(rgba[p * 4]!, rgba[p * 4 + 1]!, rgba[p * 4 + 2]!, out, text.length + p * 4);
  return out;
}
