// One per WebGL2 context: what every full-screen pass shares. It owns the full-screen
// triangle (a vertex array drawn with gl_VertexID, shaders/passes/fullscreen.vert) and
// a program cache (a pass asks for its program by name; passes of the same kind share
// one), and is made again after a lost context is restored (the old one's objects died
// with it).
import fullscreenVert from '../../../shaders/passes/fullscreen.vert?raw';
import { Program } from './program';
import type { ShaderDefines } from './shaderConstants';

export class GpuContext {
  private readonly triangle: WebGLVertexArrayObject;
  private readonly programs = new Map<string, Program>();

  constructor(readonly gl: WebGL2RenderingContext) {
    const vao = gl.createVertexArray();
    if (!vao) throw new Error('could not create a vertex array (context lost?)');
    this.triangle = vao;
  }

  /** The cached program of a pass: `label` names it (and its shader files), defines vary it. */
  program(label: string, fragmentSource: string, defines: ShaderDefines = {}, vertexSource: string = fullscreenVert): Program {
    const key = `${label}\n${JSON.stringify(defines)}`;
    let p = this.programs.get(key);
    if (!p) {
      p = new Program(this.gl, vertexSource, fragmentSource, label, defines);
      this.programs.set(key, p);
    }
    return p;
  }

  /** One triangle covering the viewport (the caller's pass state restores the vertex array). */
  drawTriangle(): void {
    this.gl.bindVertexArray(this.triangle);
    this.gl.drawArrays(this.gl.TRIANGLES, 0, 3);
  }

  dispose(): void {
    for (const p of this.programs.values()) p.dispose();
    this.programs.clear();
    this.gl.deleteVertexArray(this.triangle);
  }
}
