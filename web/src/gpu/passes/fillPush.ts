// GPU pass: the push of the hole fill's pyramid (shaders/passes/fillPush.frag), from the
// coarsest level down, into a cube with the same levels (sampled by direction: seamless).
import frag from '../../../../shaders/passes/fillPush.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { type LayeredTarget, type MipChainTarget, useLevels } from '../targets';

export class FillPushPass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'fillPush', frag, { blend: null, textureUnits: [0, 1] });
  }

  /** pulled: the pyramid's levels (FillPullPass); pushed: a cube with as many levels. */
  run(pulled: readonly LayeredTarget[], pushed: MipChainTarget): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(1, gl.TEXTURE_CUBE_MAP, pushed.texture, 'uAbove');
      for (let level = pushed.levels - 1; level >= 0; level--) {
        this.bindTexture(0, gl.TEXTURE_2D_ARRAY, pulled[level]!.texture, 'uPulled');
        const top = level === pushed.levels - 1;
        // Sample only the level above (the one rendered is outside [base, max]: no feedback loop).
        gl.activeTexture(gl.TEXTURE1);
        if (!top) useLevels(gl, gl.TEXTURE_CUBE_MAP, level + 1, level + 1);
        gl.uniform1i(p.uniform('uTop'), top ? 1 : 0);
        const size = Math.max(1, pushed.size >> level);
        gl.uniform1f(p.uniform('uSize'), size);
        this.drawFaces(pushed.framebuffers[level]!, size);
      }
      gl.activeTexture(gl.TEXTURE1);
      useLevels(gl, gl.TEXTURE_CUBE_MAP, 0, 0); // the composite reads level 0
    });
  }
}
