// A linked WebGL2 program whose uniform lookups fail loudly: an unknown or
// misspelt uniform throws instead of silently doing nothing. Sources get the shared
// constants as #defines (shaderSource.ts), plus the program's own.
import type { ShaderDefines } from './shaderConstants';
import { shaderSource } from './shaderSource';

export class ShaderError extends Error {
  override name = 'ShaderError';
}

function compile(gl: WebGL2RenderingContext, type: number, source: string, label: string): WebGLShader {
  const shader = gl.createShader(type);
  if (!shader) throw new ShaderError(`${label}: could not create a shader (context lost?)`);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  return shader;
}

/** Throws with the shader's log if it failed to compile (asked only after a failed link: each status query is a round trip to the GPU process). */
function checkCompiled(gl: WebGL2RenderingContext, shader: WebGLShader, label: string): void {
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS) && !gl.isContextLost()) throw new ShaderError(`${label} failed to compile:\n${gl.getShaderInfoLog(shader) ?? ''}`);
}

export class Program {
  readonly handle: WebGLProgram;
  private readonly locations = new Map<string, WebGLUniformLocation>();

  constructor(
    private readonly gl: WebGL2RenderingContext,
    vertexSource: string,
    fragmentSource: string,
    readonly label: string,
    defines: ShaderDefines = {},
  ) {
    const vs = compile(gl, gl.VERTEX_SHADER, shaderSource(vertexSource, defines), `${label}.vert`);
    const fs = compile(gl, gl.FRAGMENT_SHADER, shaderSource(fragmentSource, defines), `${label}.frag`);
    const program = gl.createProgram();
    if (!program) throw new ShaderError(`${label}: could not create a program`);
    gl.attachShader(program, vs);
    gl.attachShader(program, fs);
    gl.linkProgram(program);
    try {
      if (!gl.getProgramParameter(program, gl.LINK_STATUS) && !gl.isContextLost()) {
        const log = gl.getProgramInfoLog(program) ?? '';
        try {
          // A shader that did not compile is the likelier cause: its log says where.
          checkCompiled(gl, vs, `${label}.vert`);
          checkCompiled(gl, fs, `${label}.frag`);
        } finally {
          gl.deleteProgram(program);
        }
        throw new ShaderError(`${label} failed to link:\n${log}`);
      }
    } finally {
      gl.deleteShader(vs);
      gl.deleteShader(fs);
    }
    this.handle = program;
  }

  /** Points uniform block `name` at binding point `binding` (a no-op if the program lacks it). */
  bindUniformBlock(name: string, binding: number): void {
    const index = this.gl.getUniformBlockIndex(this.handle, name);
    if (index !== this.gl.INVALID_INDEX) this.gl.uniformBlockBinding(this.handle, index, binding);
  }

  uniform(name: string): WebGLUniformLocation {
    let loc = this.locations.get(name);
    if (!loc) {
      loc = this.gl.getUniformLocation(this.handle, name) ?? undefined;
      if (!loc) throw new ShaderError(`${this.label} has no active uniform '${name}'`);
      this.locations.set(name, loc);
    }
    return loc;
  }

  use(): void {
    this.gl.useProgram(this.handle);
  }

  dispose(): void {
    this.gl.deleteProgram(this.handle);
  }
}
