// GPU pass: a small copy of an image by box filtering (shaders/passes/boxDownsample.frag),
// read back as RGB8 rows top-down: the thumbnails radiometric self-calibration compares
// (a kept 320x240 image by 5 -> 64x48; a 640x480 frame by 10).
import frag from '../../../../shaders/passes/boxDownsample.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { createRenderbufferTarget } from '../targets';

export interface Thumbnail {
  /** RGB8, 3 bytes per pixel, row 0 at the top. */
  rgb: Uint8Array;
  width: number;
  height: number;
  /** Source pixels per thumbnail pixel (integer). */
  factor: number;
}

export class BoxDownsamplePass extends FullscreenPass {
  private target: { renderbuffer: WebGLRenderbuffer; framebuffer: WebGLFramebuffer; width: number; height: number } | null = null;

  constructor(gpu: GpuContext) {
    super(gpu, 'boxDownsample', frag, { blend: null, textureUnits: [0] });
  }

  /** source: RGBA8 texture of width x height; flipped: its rows are bottom-up (GL camera image). */
  run(source: WebGLTexture, width: number, height: number, factor: number, flipped: boolean): Thumbnail {
    const gl = this.gl;
    const w = Math.max(1, Math.floor(width / factor));
    const h = Math.max(1, Math.floor(height / factor));
    const t = this.targetOf(w, h);
    const rgba = new Uint8Array(w * h * 4);
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_2D, source, 'uSource');
      gl.uniform1i(p.uniform('uFactor'), factor);
      gl.uniform2i(p.uniform('uSourceSize'), width, height);
      gl.uniform1i(p.uniform('uFlipSource'), flipped ? 1 : 0);
      this.drawInto(t.framebuffer, [0, 0, w, h]);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
    });
    const rgb = new Uint8Array(w * h * 3);
    for (let i = 0; i < w * h; i++) rgb.set(rgba.subarray(i * 4, i * 4 + 3), i * 3);
    return { rgb, width: w, height: h, factor };
  }

  private targetOf(w: number, h: number) {
    if (this.target && this.target.width === w && this.target.height === h) return this.target;
    const gl = this.gl;
    this.disposeTarget();
    const { renderbuffer, framebuffer } = createRenderbufferTarget(gl, w, h, gl.RGBA8);
    this.target = { renderbuffer, framebuffer, width: w, height: h };
    return this.target;
  }

  private disposeTarget(): void {
    if (!this.target) return;
    this.gl.deleteRenderbuffer(this.target.renderbuffer);
    this.gl.deleteFramebuffer(this.target.framebuffer);
    this.target = null;
  }

  override dispose(): void {
    this.disposeTarget();
  }
}
