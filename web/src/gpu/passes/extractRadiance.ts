// GPU pass: the extraction of HDR radiance with ambient fill into a probe's RGBA16F
// cube map (thesis 4.5.3, shaders/passes/extractRadiance.frag): radiance = accumulated
// RGB / weights, blended towards the ambient colour (from AmbientSumsPass, or a given
// one) where coverage is low; coverage in alpha.
import frag from '../../../../shaders/passes/extractRadiance.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';
import { type ExtractionInputs, bindExtractionInputs } from './ambientSums';

export class ExtractRadiancePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'extractRadiance', frag, { blend: null, textureUnits: [0, 1, 2] });
  }

  /** ambientSums: AmbientSumsPass.sums of the same inputs; ambient: a colour to use instead. */
  run(inputs: ExtractionInputs, ambientSums: WebGLTexture, output: LayeredTarget, ambient: readonly [number, number, number] | null = null): void {
    const gl = this.gl;
    this.withState((p) => {
      bindExtractionInputs(gl, p, inputs);
      this.bindTexture(2, gl.TEXTURE_2D, ambientSums, 'uAmbientSums');
      gl.uniform3fv(p.uniform('uAmbientOverride'), ambient ?? [0, 0, 0]);
      gl.uniform1i(p.uniform('uUseAmbientOverride'), ambient ? 1 : 0);
      this.drawFaces(output.framebuffers, output.size);
    });
  }
}
