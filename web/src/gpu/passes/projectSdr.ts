// GPU pass: the thesis's SDR baseline (4.4): projects a frame into a probe's SDR
// target, keeping the first value written per texel (shaders/passes/projectSdr.frag).
import frag from '../../../../shaders/passes/projectSdr.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';
import { PROJECTION_TEXTURE_UNITS, type ProjectedImage, bindImageProjection } from './projectedImage';

export class ProjectSdrPass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    const gl = gpu.gl;
    // First write wins (thesis 4.4): colour src (1 - dstA) + dst dstA, alpha max.
    const blend = { equationRgb: gl.FUNC_ADD, equationAlpha: gl.MAX, srcRgb: gl.ONE_MINUS_DST_ALPHA, dstRgb: gl.DST_ALPHA, srcAlpha: gl.ONE, dstAlpha: gl.ONE };
    super(gpu, 'projectSdr', frag, { blend, textureUnits: PROJECTION_TEXTURE_UNITS });
  }

  project(target: LayeredTarget, image: ProjectedImage, inverseResponse: WebGLTexture): void {
    this.withState((p) => {
      bindImageProjection(this.gl, p, image, inverseResponse, target.size);
      this.drawFaces(target.framebuffers, target.size);
    });
  }
}
