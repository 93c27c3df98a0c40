// The base of every full-screen pass: a cached program from the context, a declared
// state block (gpu/passState.ts: set for the pass, restored after), and draws of the
// one triangle into a framebuffer or into each face of a cube target. A pass file
// holds one pass and has its shader's base name (shaders/passes/<name>.frag).
import type { GpuContext } from './gpuContext';
import { type PassState, withPassState } from './passState';
import type { Program } from './program';
import type { ShaderDefines } from './shaderConstants';

export type Viewport = readonly [x: number, y: number, width: number, height: number];

export abstract class FullscreenPass {
  protected readonly gl: WebGL2RenderingContext;
  protected readonly program: Program;

  protected constructor(
    protected readonly gpu: GpuContext,
    label: string,
    fragmentSource: string,
    private readonly state: PassState,
    defines: ShaderDefines = {},
  ) {
    this.gl = gpu.gl;
    this.program = gpu.program(label, fragmentSource, defines);
  }

  /** Runs `body` with the program in use and the pass state set; restores the state after. */
  protected withState<T>(body: (p: Program) => T): T {
    return withPassState(this.gl, this.state, () => {
      this.program.use();
      return body(this.program);
    });
  }

  /** Binds a texture to a unit (one of the state's textureUnits) and a sampler uniform. */
  protected bindTexture(unit: number, target: number, texture: WebGLTexture | null, sampler: string): void {
    const gl = this.gl;
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(target, texture);
    gl.uniform1i(this.program.uniform(sampler), unit);
  }

  /** One draw of the full-screen triangle into `framebuffer` (inside withState()). */
  protected drawInto(framebuffer: WebGLFramebuffer | null, viewport: Viewport): void {
    const gl = this.gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
    gl.viewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    this.gpu.drawTriangle();
  }

  /** One draw per cube face into its framebuffer, telling the shader which face (uFace). */
  protected drawFaces(framebuffers: readonly WebGLFramebuffer[], size: number, faceUniform = 'uFace'): void {
    const gl = this.gl;
    const loc = this.program.uniform(faceUniform);
    gl.viewport(0, 0, size, size);
    framebuffers.forEach((fb, face) => {
      gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
      gl.uniform1i(loc, face);
      this.gpu.drawTriangle();
    });
  }

  /** Passes release what they made themselves; the program belongs to the context's cache. */
  dispose(): void {}
}
