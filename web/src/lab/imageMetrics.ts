// Image comparison for rendered objects (golden images, the evaluation's renders).

/** RMS error over pixels where either image has the object (alpha > 0), dB of full scale. */
export function objectRmsDb(a: Uint8Array, b: Uint8Array): { db: number; pixels: number } {
  let sq = 0;
  let n = 0;
  for (let i = 0; i < a.length; i += 4) {
    if (a[i + 3] === 0 && b[i + 3] === 0) continue;
    for (let c = 0; c < 3; c++) sq += (a[i + c]! - b[i + c]!) ** 2;
    n += 3;
  }
  return { db: 20 * Math.log10(Math.max(Math.sqrt(sq / Math.max(n, 1)), 1e-3) / 255), pixels: n / 3 };
}
