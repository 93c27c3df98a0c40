// GPU pass: the hole fill's up/down prior from its sums (shaders/passes/fillPriorSolve.frag)
// into a 2 x 1 RGBA32F target (alpha, beta), read by fillPull and fillComposite.
import frag from '../../../../shaders/passes/fillPriorSolve.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { ReadRect } from '../fencedRead';
import type { GpuContext } from '../gpuContext';
import { createFloatTarget2D } from '../targets';

/** Ridge on the height gradient, as a share of the summed weight (fillPriorSolve.frag). */
export const PRIOR_RIDGE = 0.05;

export class FillPriorSolvePass extends FullscreenPass {
  readonly coefficients: WebGLTexture;
  private readonly framebuffer: WebGLFramebuffer;

  constructor(gpu: GpuContext) {
    super(gpu, 'fillPriorSolve', frag, { blend: null, textureUnits: [0] });
    const t = createFloatTarget2D(this.gl, 2, 1);
    this.coefficients = t.texture;
    this.framebuffer = t.framebuffer;
  }

  /** platform: the prior is the platform's estimate, SH or cube (its scale is solved), else the fitted up/down one. */
  run(sums: WebGLTexture, platform: boolean): void {
    this.withState((p) => {
      this.bindTexture(0, this.gl.TEXTURE_2D, sums, 'uSums');
      this.gl.uniform1i(p.uniform('uPriorKind'), platform ? 1 : 0);
      this.gl.uniform1f(p.uniform('uRidge'), PRIOR_RIDGE);
      this.drawInto(this.framebuffer, [0, 0, 2, 1]);
    });
  }

  /** The coefficients as a rectangle for a fenced read (texel 0 = alpha or the platform's scale k, texel 1 = beta). */
  get coefficientsRect(): ReadRect {
    return { framebuffer: this.framebuffer, width: 2, height: 1 };
  }

  /** The prior's coefficients [alpha rgb, beta rgb] (reads back 2 texels: tests only). */
  read(): { alpha: [number, number, number]; beta: [number, number, number] } {
    const gl = this.gl;
    const px = new Float32Array(8);
    const previous = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.framebuffer);
    gl.readPixels(0, 0, 2, 1, gl.RGBA, gl.FLOAT, px);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previous);
    return { alpha: [px[0]!, px[1]!, px[2]!], beta: [px[4]!, px[5]!, px[6]!] };
  }

  override dispose(): void {
    this.gl.deleteTexture(this.coefficients);
    this.gl.deleteFramebuffer(this.framebuffer);
  }
}
