// GPU pass: the thesis's SDR baseline (4.4): projects a frame into a probe's SDR
// target, keeping the first value written per texel (shaders/passes/projectSdr.frag).
import fullscreenVert from '../../../../shaders/passes/fullscreen.vert?raw';
import frag from '../../../../shaders/passes/projectSdr.frag?raw';
import { FullscreenTriangle } from '../fullscreen';
import { Program } from '../program';
import { CUBE_FACES, type LayeredTarget, withPassState } from '../targets';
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
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, image.texture);
      gl.uniform1i(p.uniform('uImage'), 0);
      gl.activeTexture(gl.TEXTURE1);
      gl.bindTexture(gl.TEXTURE_2D, inverseResponse);
      gl.uniform1i(p.uniform('uInverseResponse'), 1);
      gl.uniform1f(p.uniform('uFaceSize'), target.size);
      const q = image.worldFromCamera.orientation;
      gl.uniform4f(p.uniform('uCameraFromWorld'), -q[0], -q[1], -q[2], q[3]);
      const k = image.intrinsics;
      gl.uniform4f(p.uniform('uIntrinsics'), k.fx, k.fy, k.cx, k.cy);
      gl.uniform2f(p.uniform('uImageSize'), k.width, k.height);
      gl.uniform1f(p.uniform('uExposureSeconds'), image.exposureSeconds);
      for (let face = 0; face < CUBE_FACES; face++) {
        gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffers[face]!);
        gl.uniform1i(p.uniform('uFace'), face);
        this.triangle.draw();
      }
      gl.activeTexture(gl.TEXTURE1);
      gl.bindTexture(gl.TEXTURE_2D, null);
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, null);
    });
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
  }
}
