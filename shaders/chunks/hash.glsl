// PCG-style integer hash (Jarzynski and Olano 2020, pcg3d reduced to one output).
// Same function as pcgHash() in web/src/common/rng.ts: integer-exact on both sides.
uint pcgHash(uint a, uint b, uint c) {
  uint x = a * 1664525u + 1013904223u;
  uint y = b * 1664525u + 1013904223u;
  uint z = c * 1664525u + 1013904223u;
  x += y * z;
  y += z * x;
  z += x * y;
  x ^= x >> 16u;
  y ^= y >> 16u;
  z ^= z >> 16u;
  x += y * z;
  return x;
}

// Standard normal from two hashes: Box-Muller on 24-bit uniforms (as hashNormal() in TS).
float hashNormal(uint seed, uint frame, uint index) {
  uint h1 = pcgHash(seed, frame, 2u * index);
  uint h2 = pcgHash(seed, frame, 2u * index + 1u);
  float u1 = (float(h1 >> 8u) + 0.5) / 16777216.0;
  float u2 = float(h2 >> 8u) / 16777216.0;
  return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}
