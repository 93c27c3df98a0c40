// Camera response curves of the simulated phone camera: linear sensor exposure x in
// [0, 1] (saturated above) -> pixel value y in [0, 1], and their inverses f^-1.
//
// 'srgb' is the IEC 61966-2-1 transfer function. 'lumicap-s-curve' is what a phone's
// tone curve looks like: a gamma-2.2 encode followed by a symmetric S (toe and
// shoulder) in the encoded domain, h(u) = u^a / (u^a + (1 - u)^a) with a = 1.6, so
// shadows and highlights are compressed, mid-tones stretched. Both are monotonic with
// an analytic inverse, so the session can carry the exact 256-entry f^-1 table.
export type ResponseName = 'srgb' | 'lumicap-s-curve';

/** Shape constants of the S-curve; the GPU shader receives them as uniforms from here. */
export const S_CURVE = { gamma: 2.2, contrast: 1.6 } as const;

export function srgbEncode(x: number): number {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * Math.pow(x, 1 / 2.4) - 0.055;
}

export function srgbDecode(y: number): number {
  return y <= 0.04045 ? y / 12.92 : Math.pow((y + 0.055) / 1.055, 2.4);
}

export function sCurveEncode(x: number): number {
  const u = Math.pow(Math.max(x, 0), 1 / S_CURVE.gamma);
  const a = Math.pow(u, S_CURVE.contrast);
  const b = Math.pow(1 - u, S_CURVE.contrast);
  return a / (a + b);
}

export function sCurveDecode(y: number): number {
  if (y <= 0) return 0;
  if (y >= 1) return 1;
  const u = 1 / (1 + Math.pow((1 - y) / y, 1 / S_CURVE.contrast));
  return Math.pow(u, S_CURVE.gamma);
}

export function responseEncode(name: ResponseName, x: number): number {
  const c = Math.min(Math.max(x, 0), 1);
  return name === 'srgb' ? srgbEncode(c) : sCurveEncode(c);
}

export function responseDecode(name: ResponseName, y: number): number {
  return name === 'srgb' ? srgbDecode(y) : sCurveDecode(y);
}

/** f^-1 at each 8-bit code value (code / 255), the table a session carries. */
export function inverseResponseTable(name: ResponseName): number[] {
  return Array.from({ length: 256 }, (_, code) => responseDecode(name, code / 255));
}
