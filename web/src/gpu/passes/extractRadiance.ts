// GPU passes: the ambient estimate (shaders/passes/ambientSums.frag, 6 x 1 sums) and the
// extraction of HDR radiance with ambient fill into a probe's RGBA16F cube map
// (shaders/passes/extractRadiance.frag). Mode 'hdr' reads the accumulation and
// falloff targets; 'sdr' reads the SDR target (coverage in alpha).
import ambientFrag from '../../../../shaders/passes/ambientSums.frag?raw';
import extractFrag from '../../../../shaders/passes/extractRadiance.frag?raw';
import fullscreenVert from '../../../../shaders/passes/fullscreen.vert?raw';
import { FullscreenTriangle } from '../fullscreen';
import { Program } from '../program';
import { CUBE_FACES, type LayeredTarget, createFloatTarget2D, withPassState } from '../targets';

/** Accumulated weight (sum of w t^2) below which a texel counts as empty. */
export const MIN_ACCUMULATED_WEIGHT = 1e-30;

export class ExtractRadiancePass {
  private readonly ambientProgram: Program;
  private readonly extractProgram: Program;
  private readonly triangle: FullscreenTriangle;
  private readonly sums: WebGLTexture;
  private readonly sumsFramebuffer: WebGLFramebuffer;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.ambientProgram = new Program(gl, fullscreenVert, ambientFrag, 'ambientSums');
    this.extractProgram = new Program(gl, fullscreenVert, extractFrag, 'extractRadiance');
    this.triangle = new FullscreenTriangle(gl);
    const target = createFloatTarget2D(gl, CUBE_FACES, 1);
    this.sums = target.texture;
    this.sumsFramebuffer = target.framebuffer;
  }

  /**
   * Writes radiance (RGB) and coverage (A) into every face of `output`. The ambient
   * colour is estimated from the captured texels unless `ambient` is given.
   */
  run(mode: 'hdr' | 'sdr', accumulation: LayeredTarget, falloff: LayeredTarget | null, output: LayeredTarget, { perChannel = true, coverageGain = 1, ambient = null as [number, number, number] | null } = {}): void {
    const gl = this.gl;
    withPassState(gl, () => {
      gl.disable(gl.BLEND);
      const bindArrays = (p: Program) => {
        gl.activeTexture(gl.TEXTURE0);
        gl.bindTexture(gl.TEXTURE_2D_ARRAY, accumulation.texture);
        gl.uniform1i(p.uniform('uAccumulation'), 0);
        gl.activeTexture(gl.TEXTURE1);
        gl.bindTexture(gl.TEXTURE_2D_ARRAY, (falloff ?? accumulation).texture);
        gl.uniform1i(p.uniform('uFalloff'), 1);
        gl.uniform1i(p.uniform('uMode'), mode === 'hdr' ? 0 : 1);
        gl.uniform1f(p.uniform('uMinWeight'), MIN_ACCUMULATED_WEIGHT);
        gl.uniform1i(p.uniform('uPerChannel'), perChannel ? 1 : 0);
        gl.uniform1f(p.uniform('uCoverageGain'), coverageGain);
      };
      const a = this.ambientProgram;
      a.use();
      bindArrays(a);
      gl.uniform1i(a.uniform('uFaceSize'), accumulation.size);
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.sumsFramebuffer);
      gl.viewport(0, 0, CUBE_FACES, 1);
      this.triangle.draw();

      const e = this.extractProgram;
      e.use();
      bindArrays(e);
      gl.activeTexture(gl.TEXTURE2);
      gl.bindTexture(gl.TEXTURE_2D, this.sums);
      gl.uniform1i(e.uniform('uAmbientSums'), 2);
      gl.uniform3fv(e.uniform('uAmbientOverride'), ambient ?? [0, 0, 0]);
      gl.uniform1i(e.uniform('uUseAmbientOverride'), ambient ? 1 : 0);
      gl.viewport(0, 0, output.size, output.size);
      this.triangle.drawFaces(output.framebuffers, e.uniform('uFace'));
      gl.bindTexture(gl.TEXTURE_2D, null);
      gl.activeTexture(gl.TEXTURE1);
      gl.bindTexture(gl.TEXTURE_2D_ARRAY, null);
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D_ARRAY, null);
    });
  }

  /** The last ambient estimate (reads back 6 texels: for UI and tests, not per frame). */
  readAmbient(): [number, number, number] {
    const gl = this.gl;
    const px = new Float32Array(CUBE_FACES * 4);
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.sumsFramebuffer);
    gl.readPixels(0, 0, CUBE_FACES, 1, gl.RGBA, gl.FLOAT, px);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    let r = 0, g = 0, b = 0, w = 0;
    for (let f = 0; f < CUBE_FACES; f++) (r += px[f * 4]!), (g += px[f * 4 + 1]!), (b += px[f * 4 + 2]!), (w += px[f * 4 + 3]!);
    return w > 0 ? [r / w, g / w, b / w] : [0, 0, 0];
  }

  dispose(): void {
    this.ambientProgram.dispose();
    this.extractProgram.dispose();
    this.triangle.dispose();
    this.gl.deleteTexture(this.sums);
    this.gl.deleteFramebuffer(this.sumsFramebuffer);
  }
}
