// Reads a GPU camera image (live AR's opaque camera texture, rows bottom-up) back to the
// CPU, downscaled by a linear blit, as RGBA8 rows top-down. Leaves the framebuffer
// bindings as it found them.
export class CameraReadback {
  private fb: WebGLFramebuffer;
  private readFb: WebGLFramebuffer;
  private target: WebGLRenderbuffer | null = null;
  private size = [0, 0];

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.fb = gl.createFramebuffer()!;
    this.readFb = gl.createFramebuffer()!;
  }

  read(texture: WebGLTexture, width: number, height: number, maxWidth: number): { pixels: Uint8Array; width: number; height: number } {
    const gl = this.gl;
    const scale = Math.min(1, maxWidth / width);
    const w = Math.max(1, Math.round(width * scale));
    const h = Math.max(1, Math.round(height * scale));
    const previousRead = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const previousDraw = gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    if (!this.target || this.size[0] !== w || this.size[1] !== h) {
      if (this.target) gl.deleteRenderbuffer(this.target);
      this.target = gl.createRenderbuffer()!;
      gl.bindRenderbuffer(gl.RENDERBUFFER, this.target);
      gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGBA8, w, h);
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.fb);
      gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, this.target);
      this.size = [w, h];
    }
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.readFb);
    gl.framebufferTexture2D(gl.READ_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, this.fb);
    // Flipped: the camera texture's row 0 is the image's bottom, readPixels' too.
    gl.blitFramebuffer(0, 0, width, height, 0, 0, w, h, gl.COLOR_BUFFER_BIT, scale === 1 ? gl.NEAREST : gl.LINEAR);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.fb);
    const bottomUp = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, bottomUp);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previousRead);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, previousDraw);
    const pixels = new Uint8Array(w * h * 4);
    for (let y = 0; y < h; y++) pixels.set(bottomUp.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
    return { pixels, width: w, height: h };
  }

  dispose(): void {
    this.gl.deleteFramebuffer(this.fb);
    this.gl.deleteFramebuffer(this.readFb);
    if (this.target) this.gl.deleteRenderbuffer(this.target);
  }
}

