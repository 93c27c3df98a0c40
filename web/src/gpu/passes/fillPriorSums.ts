// GPU pass: the sums of the hole fill's up/down prior fit (shaders/passes/fillPriorSums.frag)
// over a data layer, into a 6 x 4 RGBA32F target (no readback: fillPriorSolve reads it).
import { type PlatformEstimate, PLATFORM_CUBE_UNIT, bindFillPrior } from './fillPriorInput';
import frag from '../../../../shaders/passes/fillPriorSums.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { CUBE_FACES, type LayeredTarget, createFloatTarget2D } from '../targets';

export class FillPriorSumsPass extends FullscreenPass {
  readonly sums: WebGLTexture;
  private readonly framebuffer: WebGLFramebuffer;

  constructor(gpu: GpuContext) {
    super(gpu, 'fillPriorSums', frag, { blend: null, textureUnits: [0, PLATFORM_CUBE_UNIT] });
    const t = createFloatTarget2D(this.gl, CUBE_FACES, 4);
    this.sums = t.texture;
    this.framebuffer = t.framebuffer;
  }

  /** platform: the platform's estimate when it is the prior (its sums are needed for the scale). */
  run(data: LayeredTarget, platform: PlatformEstimate | null, emptyCube: WebGLTexture): void {
    this.withState((p) => {
      bindFillPrior(this.gl, (name) => p.uniform(name), { coefficients: null, platform, emptyCube }, 1);
      this.bindTexture(0, this.gl.TEXTURE_2D_ARRAY, data.texture, 'uData');
      this.gl.uniform1i(p.uniform('uFaceSize'), data.size);
      this.drawInto(this.framebuffer, [0, 0, CUBE_FACES, 4]);
    });
  }

  override dispose(): void {
    this.gl.deleteTexture(this.sums);
    this.gl.deleteFramebuffer(this.framebuffer);
  }
}
