// GPU pass: a radiance cube's mip chain by solid angle (shaders/passes/cubeDownsample.frag),
// instead of generateMipmap's equal-weight box, so no level gains or loses energy. Every
// reader of the chain (filtered importance sampling, the rough levels' integration, SH9,
// the irradiance cube) integrates over these levels.
import frag from '../../../../shaders/passes/cubeDownsample.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { CUBE_FACES, useLevels } from '../targets';

/** 'box': 2 x 2 children by exact solid angle; 'tent': 4 x 4 children, tent weights, across face edges. */
export type DownsampleKernel = 'box' | 'tent';

export class CubeDownsamplePass extends FullscreenPass {
  private readonly framebuffer: WebGLFramebuffer;

  constructor(gpu: GpuContext) {
    super(gpu, 'cubeDownsample', frag, { blend: null, textureUnits: [0] });
    this.framebuffer = this.gl.createFramebuffer()!;
  }

  /** Levels 1 .. levels - 1 of `texture` (a cube of face `size` with `levels` mips), each from the one below. */
  run(texture: WebGLTexture, size: number, levels: number, kernel: DownsampleKernel): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, texture, 'uSource');
      gl.uniform1i(p.uniform('uKernel'), kernel === 'box' ? 0 : 1);
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
      for (let level = 1; level < levels; level++) {
        // Sample only the finer level: the one rendered is outside [base, max] (no feedback loop).
        gl.activeTexture(gl.TEXTURE0);
        useLevels(gl, gl.TEXTURE_CUBE_MAP, level - 1, level - 1);
        const faceSize = Math.max(1, size >> level);
        gl.uniform1f(p.uniform('uFaceSize'), faceSize);
        gl.viewport(0, 0, faceSize, faceSize);
        for (let face = 0; face < CUBE_FACES; face++) {
          gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, texture, level);
          gl.uniform1i(p.uniform('uFace'), face);
          this.gpu.drawTriangle();
        }
      }
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X, null, 0);
      gl.activeTexture(gl.TEXTURE0);
      useLevels(gl, gl.TEXTURE_CUBE_MAP, 0, levels - 1); // every reader samples the whole chain
    });
  }

  override dispose(): void {
    this.gl.deleteFramebuffer(this.framebuffer);
  }
}
