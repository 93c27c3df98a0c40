// GPU pass: the hole fill's composite into a probe's map (shaders/passes/fillComposite.frag):
// data where there is data, prior x pushed ratio elsewhere, data coverage in alpha.
import frag from '../../../../shaders/passes/fillComposite.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget, MipChainTarget } from '../targets';
import { type FillPriorInput, PLATFORM_CUBE_UNIT, bindFillPrior } from './fillPriorInput';

export class FillCompositePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'fillComposite', frag, { blend: null, textureUnits: [0, 1, 2, PLATFORM_CUBE_UNIT] });
  }

  /** pushed: its level 0 is sampled (FillPushPass leaves the base level there). */
  run(data: LayeredTarget, prior: FillPriorInput, pushed: MipChainTarget, output: LayeredTarget): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_2D_ARRAY, data.texture, 'uData');
      bindFillPrior(gl, (name) => p.uniform(name), prior, 1);
      this.bindTexture(2, gl.TEXTURE_CUBE_MAP, pushed.texture, 'uPushed');
      gl.uniform1f(p.uniform('uFaceSize'), output.size);
      this.drawFaces(output.framebuffers, output.size);
    });
  }
}
