// GPU pass: an equirectangular HDR panorama to a cube map (shaders/passes/equirectToCube.frag).
import frag from '../../../../shaders/passes/equirectToCube.frag?raw';
import fullscreenVert from '../../../../shaders/passes/fullscreen.vert?raw';
import type { Panorama } from '../../sources/synthetic/panorama';
import { FullscreenTriangle } from '../fullscreen';
import { Program } from '../program';
import { type LayeredTarget, withPassState } from '../targets';

export class EquirectToCubePass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;
  private readonly panorama: WebGLTexture;

  constructor(
    private readonly gl: WebGL2RenderingContext,
    private readonly pano: Panorama,
  ) {
    this.program = new Program(gl, fullscreenVert, frag, 'equirectToCube');
    this.triangle = new FullscreenTriangle(gl);
    this.panorama = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, this.panorama);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, pano.width, pano.height, 0, gl.RGBA, gl.FLOAT, pano.rgba);
    gl.bindTexture(gl.TEXTURE_2D, null);
  }

  /** Renders into every face of target (a cube or face array), radiance x scale. */
  run(target: LayeredTarget, scale = 1): void {
    const gl = this.gl;
    const p = this.program;
    withPassState(gl, () => {
      gl.disable(gl.BLEND);
      p.use();
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, this.panorama);
      gl.uniform1i(p.uniform('uPanorama'), 0);
      gl.uniform2i(p.uniform('uPanoramaSize'), this.pano.width, this.pano.height);
      gl.uniform1f(p.uniform('uFaceSize'), target.size);
      gl.uniform1f(p.uniform('uScale'), scale);
      gl.viewport(0, 0, target.size, target.size);
      this.triangle.drawFaces(target.framebuffers, p.uniform('uFace'));
      gl.bindTexture(gl.TEXTURE_2D, null);
    });
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
    this.gl.deleteTexture(this.panorama);
  }
}
