// Rec. 709 luminance, one definition for TypeScript and GLSL (LUMINANCE_WEIGHTS is injected
// into every shader: gpu/shaderConstants.ts).
export const LUMINANCE_WEIGHTS = [0.2126, 0.7152, 0.0722] as const;

export function luminance(r: number, g: number, b: number): number {
  return LUMINANCE_WEIGHTS[0] * r + LUMINANCE_WEIGHTS[1] * g + LUMINANCE_WEIGHTS[2] * b;
}
