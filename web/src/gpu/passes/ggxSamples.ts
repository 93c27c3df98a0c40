// GGX sample sets for the specular prefilter (shaders/passes/ggxPrefilter.frag),
// computed once per level on the CPU: every output texel uses the same samples in its
// own tangent frame, so the shader only rotates and reads them. (Per-texel Hammersley
// points, square roots, trigonometry and frames were most of the pass's cost.)

/** Hammersley point i of n (radical inverse in base 2), as shaders/chunks/ggx.glsl. */
export function hammersley(i: number, n: number): [number, number] {
  let b = ((i << 16) | (i >>> 16)) >>> 0;
  b = (((b & 0x55555555) << 1) | ((b & 0xaaaaaaaa) >>> 1)) >>> 0;
  b = (((b & 0x33333333) << 2) | ((b & 0xcccccccc) >>> 2)) >>> 0;
  b = (((b & 0x0f0f0f0f) << 4) | ((b & 0xf0f0f0f0) >>> 4)) >>> 0;
  b = (((b & 0x00ff00ff) << 8) | ((b & 0xff00ff00) >>> 8)) >>> 0;
  return [i / n, b * 2.3283064365386963e-10];
}

/**
 * The samples of one prefilter level, in the tangent frame of N = +z: for each GGX half
 * vector h_k with n.l > 0, (l_k.x, l_k.y, l_k.z = n.l, source LOD) as RGBA32F texels.
 * Filtered importance sampling (Krivanek and Colbert 2007): the LOD matches the sample's
 * solid angle 1 / (N pdf), pdf = D(h) / 4 for n = v, to the source texel's 4 pi / (6 s^2),
 * plus `lodBias`, capped at the 16-texel level (generateMipmap's box-filtered 1-8 texel
 * faces are too coarse: we measured 6% error at roughness 1 without the cap).
 */
export function ggxSampleTable(alpha: number, count: number, sourceSize: number, lodBias: number): Float32Array {
  const a2 = alpha * alpha;
  const omegaP = (4 * Math.PI) / (6 * sourceSize * sourceSize);
  const maxLod = Math.max(Math.log2(sourceSize) - 4, 0);
  const out: number[] = [];
  for (let i = 0; i < count; i++) {
    const [u1, u2] = hammersley(i, count);
    const phi = 2 * Math.PI * u1;
    const cosT = Math.sqrt((1 - u2) / (1 + (a2 - 1) * u2));
    const sinT = Math.sqrt(Math.max(0, 1 - cosT * cosT));
    const h = [sinT * Math.cos(phi), sinT * Math.sin(phi), cosT];
    // l = reflect(-n, h) = 2 (n.h) h - n with n = +z.
    const l = [2 * cosT * h[0]!, 2 * cosT * h[1]!, 2 * cosT * h[2]! - 1];
    if (l[2]! <= 0) continue;
    const d = cosT * cosT * (a2 - 1) + 1;
    const pdf = a2 / (Math.PI * d * d) / 4;
    const omegaS = 1 / (count * pdf + 1e-6);
    const lod = Math.min(Math.max(0.5 * Math.log2(omegaS / omegaP) + lodBias, 0), maxLod);
    out.push(l[0]!, l[1]!, l[2]!, lod);
  }
  return new Float32Array(out);
}
