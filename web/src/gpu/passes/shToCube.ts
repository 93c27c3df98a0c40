// GPU pass: 9 SH radiance coefficients to a cube map (shaders/passes/shToCube.frag).
import fullscreenVert from '../../../../shaders/passes/fullscreen.vert?raw';
import frag from '../../../../shaders/passes/shToCube.frag?raw';
import { FullscreenTriangle } from '../fullscreen';
import { Program } from '../program';
import { type LayeredTarget, withPassState } from '../targets';

export class ShToCubePass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, fullscreenVert, frag, 'shToCube');
    this.triangle = new FullscreenTriangle(gl);
  }

  /** coefficients: 27 floats, RGB per coefficient, WebXR's order (the same as sh9.glsl's). */
  run(coefficients: ArrayLike<number>, target: LayeredTarget): void {
    if (coefficients.length < 27) throw new Error(`SH lighting needs 27 coefficients, got ${coefficients.length}`);
    const gl = this.gl;
    const p = this.program;
    withPassState(gl, () => {
      gl.disable(gl.BLEND);
      p.use();
      gl.uniform3fv(p.uniform('uCoefficients'), Float32Array.from({ length: 27 }, (_, i) => coefficients[i]!));
      gl.uniform1f(p.uniform('uFaceSize'), target.size);
      gl.viewport(0, 0, target.size, target.size);
      this.triangle.drawFaces(target.framebuffers, p.uniform('uFace'));
    });
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
  }
}
