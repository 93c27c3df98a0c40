// Seeded randomness. Everything random in lumicap (synthetic trajectories, noise,
// pose error) comes from a seed, so the same seed gives the same frames.

/** SplitMix64 (Vigna) on BigInt: portable and exact; for per-frame draws, not per pixel. */
export class SplitMix64 {
  private state: bigint;
  constructor(seed: number) {
    this.state = BigInt(Math.trunc(seed)) & 0xffffffffffffffffn;
  }
  next(): bigint {
    this.state = (this.state + 0x9e3779b97f4a7c15n) & 0xffffffffffffffffn;
    let z = this.state;
    z = ((z ^ (z >> 30n)) * 0xbf58476d1ce4e5b9n) & 0xffffffffffffffffn;
    z = ((z ^ (z >> 27n)) * 0x94d049bb133111ebn) & 0xffffffffffffffffn;
    return z ^ (z >> 31n);
  }
  /** Uniform in [lo, hi). */
  uniform(lo = 0, hi = 1): number {
    return lo + (hi - lo) * (Number(this.next() >> 11n) / 9007199254740992);
  }
  /** Standard normal (Box-Muller). */
  normal(): number {
    const u = Math.max(this.uniform(), 1e-300);
    return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * this.uniform());
  }
}

/**
 * PCG-style 32-bit integer hash (Jarzynski and Olano 2020, "pcg3d" reduced to one
 * output). Used per pixel for sensor noise; shaders/chunks/hash.glsl is the same
 * function in GLSL, and both are integer-exact, so CPU and GPU draw the same noise.
 */
export function pcgHash(a: number, b: number, c: number): number {
  let x = Math.imul(a >>> 0, 1664525) + 1013904223;
  let y = Math.imul(b >>> 0, 1664525) + 1013904223;
  let z = Math.imul(c >>> 0, 1664525) + 1013904223;
  x >>>= 0;
  y >>>= 0;
  z >>>= 0;
  x = (x + Math.imul(y, z)) >>> 0;
  y = (y + Math.imul(z, x)) >>> 0;
  z = (z + Math.imul(x, y)) >>> 0;
  x ^= x >>> 16;
  y ^= y >>> 16;
  z ^= z >>> 16;
  x = (x + Math.imul(y, z)) >>> 0;
  return x >>> 0;
}
