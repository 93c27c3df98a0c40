// The hit-test reticle of live AR: a flat ring where the placement ray meets a surface.
import type { GpuContext } from '../gpu/gpuContext';
import { type PassState, withPassState } from '../gpu/passState';
import type { Program } from '../gpu/program';
import type { Mat4 } from './cameraMatrices';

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
  private readonly gl: WebGL2RenderingContext;
  private readonly program: Program;
  private readonly vao: WebGLVertexArrayObject;
  private readonly buffer: WebGLBuffer;
  private readonly count: number;
  private readonly state: PassState;

  constructor(gpu: GpuContext) {
    const gl = gpu.gl;
    this.gl = gl;
    this.program = gpu.program('reticle', FRAG, {}, VERT);
    // Alpha blending over the camera image, no depth test; restored after each draw.
    this.state = { blend: { equationRgb: gl.FUNC_ADD, equationAlpha: gl.FUNC_ADD, srcRgb: gl.SRC_ALPHA, dstRgb: gl.ONE_MINUS_SRC_ALPHA, srcAlpha: gl.SRC_ALPHA, dstAlpha: gl.ONE_MINUS_SRC_ALPHA }, textureUnits: [] };
    const v: number[] = [];
    for (let i = 0; i <= 48; i++) v.push(i, 0, i, 1); // a triangle strip around the ring
    this.count = v.length / 2;
    const previousVao = gl.getParameter(gl.VERTEX_ARRAY_BINDING) as WebGLVertexArrayObject | null;
    const previousBuffer = gl.getParameter(gl.ARRAY_BUFFER_BINDING) as WebGLBuffer | null;
    this.vao = gl.createVertexArray()!;
    gl.bindVertexArray(this.vao);
    this.buffer = gl.createBuffer()!;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(v), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
    gl.bindVertexArray(previousVao);
    gl.bindBuffer(gl.ARRAY_BUFFER, previousBuffer);
  }

  /** Into the bound framebuffer and viewport; leaves the GL state as it was. */
  draw(clipFromWorld: Mat4, worldFromReticle: Float32Array): void {
    const gl = this.gl;
    withPassState(gl, this.state, () => {
      this.program.use();
      gl.uniformMatrix4fv(this.program.uniform('uClipFromWorld'), false, clipFromWorld);
      gl.uniformMatrix4fv(this.program.uniform('uWorldFromReticle'), false, worldFromReticle);
      gl.bindVertexArray(this.vao);
      gl.drawArrays(gl.TRIANGLE_STRIP, 0, this.count);
    });
  }

  dispose(): void {
    this.gl.deleteVertexArray(this.vao);
    this.gl.deleteBuffer(this.buffer);
  }
}
