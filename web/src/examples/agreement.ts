// How close two RGBA8 renders of the same object are, on the object's pixels only (alpha >
// 0 in both): 20 log10(rms / 255) over RGB, the measure the eval and the glTF issue use.
export interface Agreement {
  db: number;
  rms: number;
  /** Pixels where both renders have the object. */
  pixels: number;
  /** Pixels where exactly one has it (silhouette differences). */
  maskMismatch: number;
}

export function objectPixelAgreement(a: Uint8Array, b: Uint8Array): Agreement {
  if (a.length !== b.length) throw new Error('the renders differ in size');
  let sq = 0;
  let pixels = 0;
  let mismatch = 0;
  for (let p = 0; p < a.length; p += 4) {
    const inA = a[p + 3]! > 0;
    const inB = b[p + 3]! > 0;
    if (inA !== inB) mismatch++;
    if (!inA || !inB) continue;
    for (let c = 0; c < 3; c++) sq += (a[p + c]! - b[p + c]!) ** 2;
    pixels++;
  }
  const rms = pixels > 0 ? Math.sqrt(sq / (3 * pixels)) : Number.NaN;
  return { db: 20 * Math.log10(Math.max(rms, 1e-9) / 255), rms, pixels, maskMismatch: mismatch };
}
