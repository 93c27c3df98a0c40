// GPU pass: diffuse irradiance / pi as a small cube map by cosine importance sampling
// over the radiance's mip chain (shaders/passes/irradianceConvolve.frag): the thesis's
// alternative to SH for diffuse light (3.3.5).
import frag from '../../../../shaders/passes/irradianceConvolve.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';

export class IrradianceConvolvePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'irradianceConvolve', frag, { blend: null, textureUnits: [0] });
  }

  /** source: radiance cube with its mip chain; output: a size x size cube target. */
  run(source: LayeredTarget, output: LayeredTarget, sampleCount = 1024): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, source.texture, 'uSource');
      gl.uniform1f(p.uniform('uSourceSize'), source.size);
      gl.uniform1f(p.uniform('uFaceSize'), output.size);
      gl.uniform1i(p.uniform('uSampleCount'), sampleCount);
      this.drawFaces(output.framebuffers, output.size);
    });
  }
}
