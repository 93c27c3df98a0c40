// What the passes that read the hole fill's prior (shaders/chunks/fillPrior.glsl) are
// given: its coefficients texture, its kind and the platform's estimate.

/**
 * The platform's light estimate as the prior's shape (live AR): WebXR light estimation's
 * SH9 radiance (27 floats, coefficient-major RGB) or its reflection cube map, copied into
 * the capture's space (PlatformCubeCopyPass: an RGBA16F cube of linear radiance).
 */
export type PlatformEstimate = { kind: 'sh'; sh: Float32Array } | { kind: 'cube'; cube: WebGLTexture };

export interface FillPriorInput {
  /** 2 x 1 RGBA32F (FillPriorSolvePass.coefficients), or null where the pass computes the sums the solve reads. */
  coefficients: WebGLTexture | null;
  /** The platform's estimate, or null: the fitted up/down prior. */
  platform: PlatformEstimate | null;
  /** Bound to uPlatformCube when the estimate is not a cube (a sampler's unit keeps one type). */
  emptyCube: WebGLTexture;
}

/** The texture unit of uPlatformCube in every pass that reads the prior (their other units are 0..2). */
export const PLATFORM_CUBE_UNIT = 3;

const NO_SH = new Float32Array(27);

/** The prior's kind as fillPrior.glsl numbers it: 0 fitted, 1 the platform's SH, 2 its cube. */
export function priorKind(platform: PlatformEstimate | null): 0 | 1 | 2 {
  return platform === null ? 0 : platform.kind === 'sh' ? 1 : 2;
}

/** Sets the prior's uniforms on the program in use; `unit` is the texture unit for uPrior. */
export function bindFillPrior(gl: WebGL2RenderingContext, uniform: (name: string) => WebGLUniformLocation, prior: FillPriorInput, unit: number): void {
  if (prior.coefficients) {
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, prior.coefficients);
    gl.uniform1i(uniform('uPrior'), unit);
  }
  const p = prior.platform;
  gl.uniform1i(uniform('uPriorKind'), priorKind(p));
  gl.uniform3fv(uniform('uPlatformSh'), p?.kind === 'sh' ? p.sh : NO_SH);
  gl.activeTexture(gl.TEXTURE0 + PLATFORM_CUBE_UNIT);
  gl.bindTexture(gl.TEXTURE_CUBE_MAP, p?.kind === 'cube' ? p.cube : prior.emptyCube);
  gl.uniform1i(uniform('uPlatformCube'), PLATFORM_CUBE_UNIT);
}
