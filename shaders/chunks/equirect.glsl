// Equirectangular panorama lookup, the mapping of web/src/sources/synthetic/panorama.ts:
// u = atan(d.x, -d.z) / 2pi + 1/2, v = acos(d.y) / pi, row 0 at the top; bilinear,
// wrapping in u and clamping in v, done by hand with texelFetch so it is exact and
// independent of the hardware's filtering precision.
vec3 sampleEquirect(highp sampler2D pano, ivec2 size, vec3 d) {
  float u = atan(d.x, -d.z) / 6.283185307179586 + 0.5;
  float v = acos(clamp(d.y, -1.0, 1.0)) / 3.141592653589793;
  vec2 f = vec2(u * float(size.x), v * float(size.y)) - 0.5;
  vec2 i0 = floor(f);
  vec2 t = f - i0;
  int xa = int(i0.x) % size.x;
  if (xa < 0) xa += size.x;
  int xb = (xa + 1) % size.x;
  int ya = clamp(int(i0.y), 0, size.y - 1);
  int yb = clamp(int(i0.y) + 1, 0, size.y - 1);
  vec3 a = mix(texelFetch(pano, ivec2(xa, ya), 0).rgb, texelFetch(pano, ivec2(xb, ya), 0).rgb, t.x);
  vec3 b = mix(texelFetch(pano, ivec2(xa, yb), 0).rgb, texelFetch(pano, ivec2(xb, yb), 0).rgb, t.x);
  return mix(a, b, t.y);
}
