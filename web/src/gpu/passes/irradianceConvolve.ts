// GPU pass: diffuse irradiance / pi as a small cube map, summed over every texel of a small
// mip of the radiance, or of the residual, whose compact sources shading adds in closed
// form (shaders/passes/irradianceConvolve.frag): the thesis's alternative to SH for
// diffuse light (3.3.5), and the r = 1 node of the specular read (common/specularLod.ts).
import frag from '../../../../shaders/passes/irradianceConvolve.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';

export class IrradianceConvolvePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'irradianceConvolve', frag, { blend: null, textureUnits: [0] });
  }

  /**
   * source: radiance (or residual) cube with its mip chain; output: a size x size cube
   * target. The sum runs over the source's `integrateSize`-texel mip (or level 0 if
   * smaller): 6 integrateSize^2 texels per output.
   */
  run(source: LayeredTarget, output: LayeredTarget, integrateSize: number): void {
    const gl = this.gl;
    const n = Math.min(integrateSize, source.size);
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, source.texture, 'uSource');
      gl.uniform1i(p.uniform('uIntegrateSize'), n);
      gl.uniform1f(p.uniform('uIntegrateLod'), Math.log2(source.size / n));
      gl.uniform1f(p.uniform('uFaceSize'), output.size);
      this.drawFaces(output.framebuffers, output.size);
    });
  }
}
