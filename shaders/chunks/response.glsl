// Camera response curves of web/src/sources/synthetic/cameraResponse.ts (linear
// exposure in [0, 1] -> pixel value). The S-curve's constants come in as uniforms.
float srgbEncode(float x) {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

float sCurveEncode(float x, vec2 gammaContrast) {
  float u = pow(max(x, 0.0), 1.0 / gammaContrast.x);
  float a = pow(u, gammaContrast.y);
  float b = pow(1.0 - u, gammaContrast.y);
  return a / (a + b);
}

// response: 0 sRGB, 1 lumicap S-curve.
float responseEncode(int response, vec2 gammaContrast, float x) {
  float c = clamp(x, 0.0, 1.0);
  return response == 0 ? srgbEncode(c) : sCurveEncode(c, gammaContrast);
}
