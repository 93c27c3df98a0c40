// IEEE 754 binary16 <-> number, on the CPU (the GPU's RGBA16F maps, the half-float
// exports). floatToHalf rounds to nearest, ties to even, as the GPU's conversions do;
// three.js's DataUtils.toHalfFloat truncates (one ulp, 2^-10, where rounding gives 2^-11).

/** Largest finite half. Values above it are clamped to it, not turned into infinity. */
export const HALF_MAX = 65504;

const f32 = new Float32Array(1);
const u32 = new Uint32Array(f32.buffer);

/** The nearest binary16 (ties to even); NaN stays NaN, beyond HALF_MAX clamps to it. */
export function floatToHalf(v: number): number {
  f32[0] = v;
  const x = u32[0]!;
  const sign = (x >>> 16) & 0x8000;
  const biased = (x >>> 23) & 0xff;
  let m = x & 0x7fffff;
  if (biased === 0xff) return m ? 0x7e00 : sign | 0x7bff;
  const e = biased - 127 + 15;
  if (e >= 31) return sign | 0x7bff;
  if (e <= 0) {
    // Subnormal half: the implicit bit joins the mantissa, shifted into 10 bits.
    if (e < -10) return sign;
    m |= 0x800000;
    const shift = 14 - e;
    let h = m >>> shift;
    const rest = m & ((1 << shift) - 1);
    const half = 1 << (shift - 1);
    if (rest > half || (rest === half && h & 1)) h++;
    return sign | h;
  }
  let h = (e << 10) | (m >>> 13);
  const rest = m & 0x1fff;
  if (rest > 0x1000 || (rest === 0x1000 && h & 1)) h++; // a carry into the exponent is still right
  return sign | Math.min(h, 0x7bff);
}

/** A binary16 as a number (exact: every half is a float). */
export function halfToFloat(h: number): number {
  const sign = h & 0x8000 ? -1 : 1;
  const exponent = (h >> 10) & 0x1f;
  const mantissa = h & 0x3ff;
  if (exponent === 0) return sign * mantissa * 2 ** -24;
  if (exponent === 31) return mantissa ? Number.NaN : sign * Number.POSITIVE_INFINITY;
  return sign * (1 + mantissa / 1024) * 2 ** (exponent - 15);
}

/** Float data as halves, rounded to nearest. */
export function toHalves(data: ArrayLike<number>): Uint16Array {
  const out = new Uint16Array(data.length);
  for (let k = 0; k < data.length; k++) out[k] = floatToHalf(data[k]!);
  return out;
}

/** Every binary16's value, by bit pattern (256 KB, made on first use). */
let halfTable: Float32Array | null = null;

/**
 * Halves to floats by table lookup, into `out` (same length). 65536 values (one 128-px
 * face, converted on a frame by a map's CPU copy) take 0.25-0.28 ms, halfToFloat per value
 * 6.3-7.9 ms (Node 20 on this project's 2-core EPYC, after a warm-up).
 */
export function halvesToFloats(halves: Uint16Array, out: Float32Array): Float32Array {
  if (out.length !== halves.length) throw new Error(`halvesToFloats: ${halves.length} halves into ${out.length} floats`);
  if (!halfTable) {
    halfTable = new Float32Array(65536);
    for (let h = 0; h < 65536; h++) halfTable[h] = halfToFloat(h);
  }
  const table = halfTable;
  for (let k = 0; k < halves.length; k++) out[k] = table[halves[k]!]!;
  return out;
}
