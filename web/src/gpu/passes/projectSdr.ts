// GPU pass: the thesis's SDR baseline (4.4): projects a frame into a probe's SDR
// target, keeping the first value written per texel (shaders/passes/projectSdr.frag).
import fullscreenVert from '../../../../shaders/passes/fullscreen.vert?raw';
import frag from '../../../../shaders/passes/projectSdr.frag?raw';
import { FullscreenTriangle } from '../fullscreen';
import { Program } from '../program';
import { bindImageProjection, unbindImageProjection } from './imageProjection';
import { type LayeredTarget, withPassState } from '../targets';
import type { StoredImage } from '../../capture/imageStore';

export class ProjectSdrPass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, fullscreenVert, frag, 'projectSdr');
    this.triangle = new FullscreenTriangle(gl);
  }

  project(target: LayeredTarget, image: StoredImage, inverseResponse: WebGLTexture): void {
    const gl = this.gl;
    const p = this.program;
    withPassState(gl, () => {
      p.use();
      gl.enable(gl.BLEND);
      // First write wins: src (1 - dstA) + dst dstA for colour, max for alpha.
      gl.blendFuncSeparate(gl.ONE_MINUS_DST_ALPHA, gl.DST_ALPHA, gl.ONE, gl.ONE);
      gl.blendEquationSeparate(gl.FUNC_ADD, gl.MAX);
      gl.viewport(0, 0, target.size, target.size);
      bindImageProjection(gl, p, image, inverseResponse, target.size);
      this.triangle.drawFaces(target.framebuffers, p.uniform('uFace'));
      unbindImageProjection(gl);
    });
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
  }
}
