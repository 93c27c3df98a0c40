// The hit-test reticle of live AR: a flat ring where the placement ray meets a surface.
import type { Mat4 } from './cameraMatrices';
import { Program } from '../gpu/program';

const VERT = `#version 300 es
layout(location = 0) in vec2 aRing; // (angle index, inner/outer)
uniform mat4 uClipFromWorld;
uniform mat4 uWorldFromReticle; // the hit pose: its y axis is the surface normal
const float SEGMENTS = 48.0;
void main() {
  float a = aRing.x / SEGMENTS * 6.283185307179586;
  float r = mix(0.08, 0.1, aRing.y);
  gl_Position = uClipFromWorld * uWorldFromReticle * vec4(r * cos(a), 0.0, r * sin(a), 1.0);
}`;

const FRAG = `#version 300 es
precision mediump float;
out vec4 outColour;
void main() { outColour = vec4(1.0, 1.0, 1.0, 0.9); }`;

export class ReticleRenderer {
  private readonly program: Program;
  private readonly vao: WebGLVertexArrayObject;
  private readonly buffer: WebGLBuffer;
  private readonly count: number;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, VERT, FRAG, 'reticle');
    const v: number[] = [];
    for (let i = 0; i <= 48; i++) v.push(i, 0, i, 1); // a triangle strip around the ring
    this.count = v.length / 2;
    this.vao = gl.createVertexArray()!;
    gl.bindVertexArray(this.vao);
    this.buffer = gl.createBuffer()!;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(v), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
    gl.bindVertexArray(null);
  }

  draw(clipFromWorld: Mat4, worldFromReticle: Float32Array): void {
    const gl = this.gl;
    this.program.use();
    gl.uniformMatrix4fv(this.program.uniform('uClipFromWorld'), false, clipFromWorld);
    gl.uniformMatrix4fv(this.program.uniform('uWorldFromReticle'), false, worldFromReticle);
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.disable(gl.DEPTH_TEST);
    gl.bindVertexArray(this.vao);
    gl.drawArrays(gl.TRIANGLE_STRIP, 0, this.count);
    gl.bindVertexArray(null);
    gl.disable(gl.BLEND);
  }

  dispose(): void {
    this.program.dispose();
    this.gl.deleteVertexArray(this.vao);
    this.gl.deleteBuffer(this.buffer);
  }
}
