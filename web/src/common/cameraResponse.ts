// Camera response curves: linear sensor exposure x in [0, 1] (saturated above) -> pixel
// value y in [0, 1], per channel, and their inverses f^-1. The synthetic camera renders
// with them, sessions name them, and sRGB is what capture assumes until it knows better.
//
//   'srgb'                  the IEC 61966-2-1 transfer function, every channel;
//   'lumicap-s-curve'       what a phone's tone curve looks like: a gamma-2.2 encode followed
//                           by a symmetric S (toe and shoulder) in the encoded domain,
//                           h(u) = u^a / (u^a + (1 - u)^a), a = 1.6: shadows and highlights
//                           compressed, mid-tones stretched;
//   'lumicap-rgb-s-curves'  a different S-curve per channel (gamma, contrast) = R (2.0, 1.4),
//                           G (2.2, 1.6), B (2.5, 1.8): a camera whose channels are tone-mapped
//                           apart (white balance after a per-channel curve);
//   'lumicap-shoulder'      a strong highlight shoulder before the sRGB encode,
//                           y = srgb(k x / (1 + (k - 1) x)), k = 4 (Reinhard-like): mid-tones
//                           lifted 3-4x, the top two stops squeezed into the last codes, as
//                           phone HDR tone mapping does.
// All are monotonic with analytic inverses, so a session can carry exact f^-1 tables.

export const RESPONSE_NAMES = ['srgb', 'lumicap-s-curve', 'lumicap-rgb-s-curves', 'lumicap-shoulder'] as const;
export type ResponseName = (typeof RESPONSE_NAMES)[number];

/** One channel's curve; the GPU shader gets the same numbers as uniforms (syntheticCamera.ts). */
export type ChannelCurve = { kind: 'srgb' } | { kind: 's-curve'; gamma: number; contrast: number } | { kind: 'shoulder'; k: number };

/** Shape constants of the default S-curve. */
export const S_CURVE = { gamma: 2.2, contrast: 1.6 } as const;

export const RESPONSE_CURVES: Record<ResponseName, readonly [ChannelCurve, ChannelCurve, ChannelCurve]> = {
  srgb: [{ kind: 'srgb' }, { kind: 'srgb' }, { kind: 'srgb' }],
  'lumicap-s-curve': [0, 1, 2].map(() => ({ kind: 's-curve', ...S_CURVE })) as unknown as readonly [ChannelCurve, ChannelCurve, ChannelCurve],
  'lumicap-rgb-s-curves': [
    { kind: 's-curve', gamma: 2.0, contrast: 1.4 },
    { kind: 's-curve', gamma: 2.2, contrast: 1.6 },
    { kind: 's-curve', gamma: 2.5, contrast: 1.8 },
  ],
  'lumicap-shoulder': [0, 1, 2].map(() => ({ kind: 'shoulder', k: 4 })) as unknown as readonly [ChannelCurve, ChannelCurve, ChannelCurve],
};

export function srgbEncode(x: number): number {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * Math.pow(x, 1 / 2.4) - 0.055;
}

export function srgbDecode(y: number): number {
  return y <= 0.04045 ? y / 12.92 : Math.pow((y + 0.055) / 1.055, 2.4);
}

export function sCurveEncode(x: number, gamma: number = S_CURVE.gamma, contrast: number = S_CURVE.contrast): number {
  const u = Math.pow(Math.max(x, 0), 1 / gamma);
  const a = Math.pow(u, contrast);
  const b = Math.pow(1 - u, contrast);
  return a / (a + b);
}

export function sCurveDecode(y: number, gamma: number = S_CURVE.gamma, contrast: number = S_CURVE.contrast): number {
  if (y <= 0) return 0;
  if (y >= 1) return 1;
  const u = 1 / (1 + Math.pow((1 - y) / y, 1 / contrast));
  return Math.pow(u, gamma);
}

function curveEncode(c: ChannelCurve, x: number): number {
  if (c.kind === 'srgb') return srgbEncode(x);
  if (c.kind === 's-curve') return sCurveEncode(x, c.gamma, c.contrast);
  return srgbEncode((c.k * x) / (1 + (c.k - 1) * x));
}

function curveDecode(c: ChannelCurve, y: number): number {
  if (c.kind === 'srgb') return srgbDecode(y);
  if (c.kind === 's-curve') return sCurveDecode(y, c.gamma, c.contrast);
  const z = srgbDecode(y);
  return z / (c.k - (c.k - 1) * z);
}

/** The response of channel `channel` (0 R, 1 G, 2 B) at linear exposure x (clamped to [0, 1]). */
export function responseEncode(name: ResponseName, x: number, channel = 1): number {
  return curveEncode(RESPONSE_CURVES[name][channel]!, Math.min(Math.max(x, 0), 1));
}

export function responseDecode(name: ResponseName, y: number, channel = 1): number {
  return curveDecode(RESPONSE_CURVES[name][channel]!, y);
}

/** f^-1 of one channel at each 8-bit code value (code / 255). */
export function inverseResponseTable(name: ResponseName, channel = 1): number[] {
  return Array.from({ length: 256 }, (_, code) => responseDecode(name, code / 255, channel));
}

/** f^-1 of every channel: the table a session carries. */
export function inverseResponseTables(name: ResponseName): { r: number[]; g: number[]; b: number[] } {
  return { r: inverseResponseTable(name, 0), g: inverseResponseTable(name, 1), b: inverseResponseTable(name, 2) };
}
