// GPU pass: the debug view of a probe's radiance cube map, six faces in a cross
// (shaders/passes/cubePreview.frag), tone-mapped, into a rectangle of the canvas.
import frag from '../../../shaders/passes/cubePreview.frag?raw';
import fullscreenVert from '../../../shaders/passes/fullscreen.vert?raw';
import { FullscreenTriangle } from '../gpu/fullscreen';
import { Program } from '../gpu/program';
import { withPassState } from '../gpu/targets';

export class CubePreviewPass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, fullscreenVert, frag, 'cubePreview');
    this.triangle = new FullscreenTriangle(gl);
  }

  /** rect: x, y, width, height in canvas pixels, origin at the bottom-left. */
  draw(cube: WebGLTexture, rect: [number, number, number, number], exposure: number): void {
    const gl = this.gl;
    const p = this.program;
    withPassState(gl, () => {
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.disable(gl.BLEND);
      gl.viewport(rect[0], rect[1], rect[2], rect[3]);
      p.use();
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, cube);
      gl.uniform1i(p.uniform('uRadiance'), 0);
      gl.uniform4f(p.uniform('uRect'), rect[0], rect[1], rect[2], rect[3]);
      gl.uniform1f(p.uniform('uExposure'), exposure);
      this.triangle.draw();
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
    });
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
  }
}
