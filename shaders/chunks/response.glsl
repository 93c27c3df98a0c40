// Camera response curves of web/src/common/cameraResponse.ts (linear exposure in [0, 1]
// -> pixel value), one per channel; the kinds and their constants come in as uniforms
// from RESPONSE_CURVES there.
float srgbEncode(float x) {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

float sCurveEncode(float x, vec2 gammaContrast) {
  float u = pow(max(x, 0.0), 1.0 / gammaContrast.x);
  float a = pow(u, gammaContrast.y);
  float b = pow(1.0 - u, gammaContrast.y);
  return a / (a + b);
}

// kind: 0 sRGB, 1 S-curve (params: gamma, contrast), 2 highlight shoulder before sRGB
// (params.x = k: srgb(k x / (1 + (k - 1) x))).
float responseEncode(int kind, vec2 params, float x) {
  float c = clamp(x, 0.0, 1.0);
  if (kind == 0) return srgbEncode(c);
  if (kind == 1) return sCurveEncode(c, params);
  return srgbEncode(params.x * c / (1.0 + (params.x - 1.0) * c));
}
