#version 300 es
// Box filter by an integer factor s: output pixel (x, y) is the mean of the s x s block
// [x s, (x + 1) s) x [y s, (y + 1) s) of the source (in code space, as the camera's values
// are). Output row 0 (the first row readPixels returns) is the image's top row, as is a
// stored image's texel row 0; uFlipSource = 1 reads a source whose rows are bottom-up (a
// GL camera texture).
precision highp float;

uniform sampler2D uSource;
uniform int uFactor;
uniform ivec2 uSourceSize;
uniform int uFlipSource;

out vec4 outColor;

void main() {
  ivec2 o = ivec2(gl_FragCoord.xy);
  int rowFromTop = o.y;
  vec4 sum = vec4(0.0);
  for (int j = 0; j < uFactor; j++) {
    for (int i = 0; i < uFactor; i++) {
      int sx = o.x * uFactor + i;
      int sy = rowFromTop * uFactor + j;
      if (uFlipSource != 0) sy = uSourceSize.y - 1 - sy;
      sum += texelFetch(uSource, ivec2(sx, sy), 0);
    }
  }
  outColor = sum / float(uFactor * uFactor);
}
