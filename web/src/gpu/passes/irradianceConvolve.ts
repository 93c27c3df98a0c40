// GPU pass: diffuse irradiance / pi as a small cube map, summed over every texel of the
// radiance's 32-px mip (shaders/passes/irradianceConvolve.frag): the thesis's alternative
// to SH for diffuse light (3.3.5).
import frag from '../../../../shaders/passes/irradianceConvolve.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';

export class IrradianceConvolvePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'irradianceConvolve', frag, { blend: null, textureUnits: [0] });
  }

  /**
   * source: radiance cube with its mip chain; output: a size x size cube target. The sum
   * runs over the source's 32-texel mip (or level 0 if smaller): 6144 texels per output.
   */
  run(source: LayeredTarget, output: LayeredTarget): void {
    const gl = this.gl;
    const integrateSize = Math.min(32, source.size);
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, source.texture, 'uSource');
      gl.uniform1i(p.uniform('uIntegrateSize'), integrateSize);
      gl.uniform1f(p.uniform('uIntegrateLod'), Math.log2(source.size / integrateSize));
      gl.uniform1f(p.uniform('uFaceSize'), output.size);
      this.drawFaces(output.framebuffers, output.size);
    });
  }
}
