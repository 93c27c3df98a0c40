// What the passes that read the hole fill's prior (shaders/chunks/fillPrior.glsl) are
// given: its coefficients texture, its kind and the platform's SH9 radiance.

export interface FillPriorInput {
  /** 2 x 1 RGBA32F (FillPriorSolvePass.coefficients). */
  coefficients: WebGLTexture;
  /** WebXR light estimation's SH9 radiance (27 floats, coefficient-major RGB), or null: the fitted up/down prior. */
  platformSh: Float32Array | null;
}

const NO_SH = new Float32Array(27);

/** Sets the prior's uniforms on the program in use; `unit` is the texture unit for uPrior. */
export function bindFillPrior(gl: WebGL2RenderingContext, uniform: (name: string) => WebGLUniformLocation, prior: FillPriorInput | { coefficients: null; platformSh: Float32Array | null }, unit: number): void {
  if (prior.coefficients) {
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, prior.coefficients);
    gl.uniform1i(uniform('uPrior'), unit);
  }
  gl.uniform1i(uniform('uPriorKind'), prior.platformSh ? 1 : 0);
  gl.uniform3fv(uniform('uPlatformSh'), prior.platformSh ?? NO_SH);
}
