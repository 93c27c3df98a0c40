// GPU pass: compact sources, step 3 of 3 (shaders/passes/compactSourceResidual.frag): level
// 0 of the residual radiance (the lights' excess taken out), which the prefilter and the
// mirror read; its mip chain is made after.
import frag from '../../../../shaders/passes/compactSourceResidual.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';
import type { CompactSources } from './compactSourceSelect';
import { createTexelSampler } from './compactSourceTiles';

export class CompactSourceResidualPass extends FullscreenPass {
  private readonly sampler: WebGLSampler;

  constructor(gpu: GpuContext) {
    super(gpu, 'compactSourceResidual', frag, { blend: null, textureUnits: [0, 1] });
    this.sampler = createTexelSampler(this.gl);
  }

  run(radiance: LayeredTarget, sources: CompactSources, residual: LayeredTarget): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, radiance.texture, 'uRadiance');
      gl.bindSampler(0, this.sampler);
      this.bindTexture(1, gl.TEXTURE_2D, sources.texture, 'uSources');
      gl.uniform1i(p.uniform('uSize'), radiance.size);
      gl.uniform1f(p.uniform('uTopLod'), Math.log2(radiance.size));
      this.drawFaces(residual.framebuffers, residual.size);
      gl.bindSampler(0, null);
    });
  }

  override dispose(): void {
    this.gl.deleteSampler(this.sampler);
  }
}
