// GPU pass: the split-sum BRDF lookup (Karis 2013; shaders/passes/brdfLut.frag), made once
// per context: (scale, bias) at (NoV = x, roughness = y), texel centres.
import frag from '../../../../shaders/passes/brdfLut.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { createFloatTarget2D } from '../targets';

export interface BrdfLut {
  texture: WebGLTexture;
  framebuffer: WebGLFramebuffer;
  size: number;
}

export class BrdfLutPass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'brdfLut', frag, { blend: null, textureUnits: [] });
  }

  /** An RGBA32F size x size table. */
  create(size = 128, sampleCount = 1024): BrdfLut {
    const gl = this.gl;
    const { texture, framebuffer } = createFloatTarget2D(gl, size, size, gl.LINEAR);
    this.withState((p) => {
      gl.uniform2f(p.uniform('uSize'), size, size);
      gl.uniform1i(p.uniform('uSampleCount'), sampleCount);
      this.drawInto(framebuffer, [0, 0, size, size]);
    });
    return { texture, framebuffer, size };
  }
}
