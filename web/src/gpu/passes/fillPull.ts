// GPU pass: the pull of the hole fill's pyramid (shaders/passes/fillPull.frag): level 0
// from the data layer (ratios to the prior), each next level from the one below.
import frag from '../../../../shaders/passes/fillPull.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';
import { type FillPriorInput, PLATFORM_CUBE_UNIT, bindFillPrior } from './fillPriorInput';

export class FillPullPass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'fillPull', frag, { blend: null, textureUnits: [0, 1, PLATFORM_CUBE_UNIT] });
  }

  /** Fills every level of `pyramid` (face arrays of half the data's size, halving) from `data`. */
  run(data: LayeredTarget, prior: FillPriorInput, pyramid: readonly LayeredTarget[]): void {
    const gl = this.gl;
    this.withState((p) => {
      bindFillPrior(gl, (name) => p.uniform(name), prior, 1);
      pyramid.forEach((level, k) => {
        this.bindTexture(0, gl.TEXTURE_2D_ARRAY, (k === 0 ? data : pyramid[k - 1]!).texture, 'uChildren');
        gl.uniform1i(p.uniform('uFromData'), k === 0 ? 1 : 0);
        gl.uniform1f(p.uniform('uChildSize'), 2 * level.size);
        this.drawFaces(level.framebuffers, level.size);
      });
    });
  }
}
