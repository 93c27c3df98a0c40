// GPU pass: the debug view of a probe's radiance cube map, six faces in a cross
// (shaders/passes/cubePreview.frag), tone-mapped, into a rectangle of the canvas.
import frag from '../../../../shaders/passes/cubePreview.frag?raw';
import { FullscreenPass, type Viewport } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';

export class CubePreviewPass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'cubePreview', frag, { blend: null, textureUnits: [0] });
  }

  /** rect: x, y, width, height in canvas pixels, origin at the bottom-left. */
  draw(cube: WebGLTexture, rect: Viewport, exposure: number): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, cube, 'uRadiance');
      gl.uniform4f(p.uniform('uRect'), rect[0], rect[1], rect[2], rect[3]);
      gl.uniform1f(p.uniform('uExposure'), exposure);
      this.drawInto(null, rect);
    });
  }
}
