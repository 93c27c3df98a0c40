// GPU pass: the current camera frame as the canvas background, letterboxed
// (shaders/passes/cameraBackdrop.frag). Takes an ImageBitmap or RGBA8 pixels.
import frag from '../../../../shaders/passes/cameraBackdrop.frag?raw';
import { FullscreenPass, type Viewport } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { createTexture2D } from '../textures';

export interface BackdropImage {
  width: number;
  height: number;
  bitmap?: ImageBitmap;
  /** RGBA8, row 0 at the top. */
  pixels?: Uint8Array;
}

export class CameraBackdropPass extends FullscreenPass {
  private readonly texture: WebGLTexture;
  private imageWidth = 0;
  private imageHeight = 0;

  constructor(gpu: GpuContext) {
    super(gpu, 'cameraBackdrop', frag, { blend: null, textureUnits: [0] });
    this.texture = createTexture2D(this.gl, this.gl.LINEAR);
  }

  upload(image: BackdropImage): void {
    const gl = this.gl;
    const previous = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
    gl.bindTexture(gl.TEXTURE_2D, this.texture);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    try {
      if (image.bitmap) gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, image.bitmap);
      else if (image.pixels) gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, image.width, image.height, 0, gl.RGBA, gl.UNSIGNED_BYTE, image.pixels);
      else throw new Error('frame image has neither a bitmap nor pixels');
    } finally {
      gl.bindTexture(gl.TEXTURE_2D, previous);
    }
    this.imageWidth = image.width;
    this.imageHeight = image.height;
  }

  /** The uploaded image as a texture (RGBA8, row 0 at the top). */
  get imageTexture(): WebGLTexture {
    return this.texture;
  }

  /** Where the image lands on the canvas (letterboxed): x, y, width, height from the bottom-left. */
  imageRect(): [number, number, number, number] {
    const w = this.gl.drawingBufferWidth;
    const h = this.gl.drawingBufferHeight;
    const scale = this.imageWidth ? Math.min(w / this.imageWidth, h / this.imageHeight) : 1;
    const iw = Math.round(this.imageWidth * scale);
    const ih = Math.round(this.imageHeight * scale);
    return [Math.round((w - iw) / 2), Math.round((h - ih) / 2), Math.max(iw, 1), Math.max(ih, 1)];
  }

  /** Draws the image over the whole canvas (outside the image rectangle: black). */
  drawToCanvas(): void {
    const gl = this.gl;
    const canvas: Viewport = [0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight];
    const [x0, y0, iw, ih] = this.imageRect();
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_2D, this.texture, 'uImage');
      gl.uniform4f(p.uniform('uViewportRect'), x0, y0, iw, ih);
      this.drawInto(null, canvas);
    });
  }

  override dispose(): void {
    this.gl.deleteTexture(this.texture);
  }
}
