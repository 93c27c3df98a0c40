// GPU pass: diffuse irradiance / pi as a small cube map, summed over every texel of the
// radiance's 32-px mip (shaders/passes/irradianceConvolve.frag): the thesis's alternative
// to SH for diffuse light (3.3.5).
import frag from '../../../../shaders/passes/irradianceConvolve.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';

/** Face size of the radiance mip the irradiance sums over: 32 (6144 texels), or the whole cube if smaller. */
export function irradianceIntegrateSize(sourceSize: number): number {
  return Math.min(32, sourceSize);
}

/** Source texels read to make one face of an outputSize irradiance cube (IblProcessor's cost model). */
export function irradianceFaceReads(outputSize: number, sourceSize: number): number {
  const n = irradianceIntegrateSize(sourceSize);
  return outputSize * outputSize * 6 * n * n;
}

export class IrradianceConvolvePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'irradianceConvolve', frag, { blend: null, textureUnits: [0] });
  }

  /**
   * source: radiance cube with its mip chain; output: a size x size cube target. The sum
   * runs over the source's 32-texel mip (or level 0 if smaller): 6144 texels per output.
   */
  run(source: LayeredTarget, output: LayeredTarget): void {
    for (let face = 0; face < output.framebuffers.length; face++) this.runFace(source, output, face);
  }

  /** One face of the output: the unit IblProcessor spreads over frames. */
  runFace(source: LayeredTarget, output: LayeredTarget, face: number): void {
    const gl = this.gl;
    const integrateSize = irradianceIntegrateSize(source.size);
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, source.texture, 'uSource');
      gl.uniform1i(p.uniform('uIntegrateSize'), integrateSize);
      gl.uniform1f(p.uniform('uIntegrateLod'), Math.log2(source.size / integrateSize));
      gl.uniform1f(p.uniform('uFaceSize'), output.size);
      gl.uniform1i(p.uniform('uFace'), face);
      gl.viewport(0, 0, output.size, output.size);
      gl.bindFramebuffer(gl.FRAMEBUFFER, output.framebuffers[face]!);
      this.gpu.drawTriangle();
    });
  }
}
