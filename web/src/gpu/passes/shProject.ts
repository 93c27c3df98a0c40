// GPU pass: a radiance cube's mip level -> SH9 radiance coefficients (Ramamoorthi and
// Hanrahan 2001; shaders/passes/shProject.frag): a 9 x 6 RGBA32F target, coefficient k
// of face f at texel (k, f), with the face's solid-angle sum in alpha; it stays on the GPU.
import frag from '../../../../shaders/passes/shProject.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { type LayeredTarget, createFloatTarget2D } from '../targets';

export interface ShTarget {
  texture: WebGLTexture;
  framebuffer: WebGLFramebuffer;
}

export class ShProjectPass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'shProject', frag, { blend: null, textureUnits: [0] });
  }

  /** The 9 x 6 RGBA32F target and its framebuffer. */
  createTarget(): ShTarget {
    return createFloatTarget2D(this.gl, 9, 6);
  }

  /** Projects mip `level` of the source (face size source.size >> level). */
  run(source: LayeredTarget, level: number, target: ShTarget): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, source.texture, 'uSource');
      gl.uniform1i(p.uniform('uLevel'), level);
      gl.uniform1i(p.uniform('uFaceSize'), Math.max(1, source.size >> level));
      this.drawInto(target.framebuffer, [0, 0, 9, 6]);
    });
  }

  /** The nine RGB coefficients (reads back 54 texels: tests and UI, not per frame). */
  readCoefficients(target: ShTarget): number[][] {
    const gl = this.gl;
    const px = new Float32Array(9 * 6 * 4);
    const previous = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, target.framebuffer);
    gl.readPixels(0, 0, 9, 6, gl.RGBA, gl.FLOAT, px);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previous);
    return combineShRows(px);
  }
}

/** Adds the six per-face rows and rescales so the solid angles total 4 pi. */
export function combineShRows(px: Float32Array): number[][] {
  let omega = 0;
  for (let f = 0; f < 6; f++) omega += px[(f * 9) * 4 + 3]!;
  const scale = (4 * Math.PI) / omega;
  const out = Array.from({ length: 9 }, () => [0, 0, 0]);
  for (let f = 0; f < 6; f++) for (let k = 0; k < 9; k++) for (let c = 0; c < 3; c++) out[k]![c] = out[k]![c]! + px[(f * 9 + k) * 4 + c]! * scale;
  return out;
}
