// One triangle covering the viewport; passes draw it with gl.drawArrays(TRIANGLES, 0, 3)
// and compute everything from gl_FragCoord (shaders/passes/fullscreen.vert).
export class FullscreenTriangle {
  private readonly vao: WebGLVertexArrayObject;
  constructor(private readonly gl: WebGL2RenderingContext) {
    const vao = gl.createVertexArray();
    if (!vao) throw new Error('could not create a vertex array (context lost?)');
    this.vao = vao;
  }
  draw(): void {
    this.gl.bindVertexArray(this.vao);
    this.gl.drawArrays(this.gl.TRIANGLES, 0, 3);
    this.gl.bindVertexArray(null);
  }
  /** Draws once into each cube face's framebuffer, telling the shader which face (uFace). */
  drawFaces(framebuffers: readonly WebGLFramebuffer[], faceUniform: WebGLUniformLocation): void {
    framebuffers.forEach((fb, face) => {
      this.gl.bindFramebuffer(this.gl.FRAMEBUFFER, fb);
      this.gl.uniform1i(faceUniform, face);
      this.draw();
    });
  }

  dispose(): void {
    this.gl.deleteVertexArray(this.vao);
  }
}
