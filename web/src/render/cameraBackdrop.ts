// GPU pass: the current camera frame as the canvas background (the object is
// composited over it in a later issue). Takes an ImageBitmap or RGBA8 pixels.
import backdropFrag from '../../../shaders/passes/cameraBackdrop.frag?raw';
import fullscreenVert from '../../../shaders/passes/fullscreen.vert?raw';
import type { FrameImage } from '../sources/frame';
import { FullscreenTriangle } from '../gpu/fullscreen';
import { Program } from '../gpu/program';

export class CameraBackdropPass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;
  private readonly texture: WebGLTexture;
  private imageWidth = 0;
  private imageHeight = 0;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, fullscreenVert, backdropFrag, 'cameraBackdrop');
    this.triangle = new FullscreenTriangle(gl);
    this.texture = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, this.texture);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    gl.bindTexture(gl.TEXTURE_2D, null);
  }

  upload(image: FrameImage): void {
    const gl = this.gl;
    gl.bindTexture(gl.TEXTURE_2D, this.texture);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    if (image.bitmap) gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, image.bitmap);
    else if (image.pixels) gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, image.width, image.height, 0, gl.RGBA, gl.UNSIGNED_BYTE, image.pixels);
    else throw new Error('frame image has neither a bitmap nor pixels');
    gl.bindTexture(gl.TEXTURE_2D, null);
    this.imageWidth = image.width;
    this.imageHeight = image.height;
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

  draw(): void {
    const gl = this.gl;
    const w = gl.drawingBufferWidth;
    const h = gl.drawingBufferHeight;
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, w, h);
    const [x0, y0, iw, ih] = this.imageRect();
    this.program.use();
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D, this.texture);
    gl.uniform1i(this.program.uniform('uImage'), 0);
    gl.uniform4f(this.program.uniform('uViewportRect'), x0, y0, iw, ih);
    this.triangle.draw();
    gl.bindTexture(gl.TEXTURE_2D, null);
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
    this.gl.deleteTexture(this.texture);
  }
}
