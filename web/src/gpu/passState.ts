// The GL state a pass changes, declared up front, and a helper that sets it for the
// pass and afterwards restores exactly what was there before (not the defaults): a pass
// leaves the context as it found it, whoever called it (the app, live AR's XR layer, a
// test).
//
// Saved and restored every time: the draw and read framebuffer bindings, the viewport, the
// current program, the vertex array, the active texture unit. Saved and restored when
// the pass declares them: blending (enable, equations, factors), depth test and write,
// face culling, and the 2D / cube / 2D-array bindings of the texture units it uses.
// Every value is read without a round trip to the GPU process: the blend state and depth
// function from glStateMirror.ts, the rest cached by the browser.
import { type BlendState, mirroredState } from './glStateMirror';

export type { BlendState };

export interface PassState {
  /** null: blending off for the pass; a BlendState: on, with these equations and factors. */
  blend: BlendState | null;
  /** Depth test on with LEQUAL (the object renderer); default off. */
  depthTest?: boolean;
  /** Back-face culling on; default off. */
  cullFace?: boolean;
  /** Texture units the pass binds (their 2D, cube and 2D-array bindings are restored). */
  textureUnits: readonly number[];
}

/** Additive blending on every channel (HDR accumulation). */
export const ADDITIVE_BLEND = (gl: WebGL2RenderingContext): BlendState => ({ equationRgb: gl.FUNC_ADD, equationAlpha: gl.FUNC_ADD, srcRgb: gl.ONE, dstRgb: gl.ONE, srcAlpha: gl.ONE, dstAlpha: gl.ONE });

interface SavedState {
  drawFramebuffer: WebGLFramebuffer | null;
  readFramebuffer: WebGLFramebuffer | null;
  viewport: Int32Array;
  program: WebGLProgram | null;
  vertexArray: WebGLVertexArrayObject | null;
  activeTexture: number;
  blendEnabled?: boolean;
  blend?: BlendState;
  depthTest?: boolean;
  depthFunc?: number;
  cullFace?: boolean;
  textures: Array<{ unit: number; tex2d: WebGLTexture | null; cube: WebGLTexture | null; array: WebGLTexture | null }>;
}

function save(gl: WebGL2RenderingContext, s: PassState): SavedState {
  const saved: SavedState = {
    drawFramebuffer: gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null,
    readFramebuffer: gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null,
    viewport: gl.getParameter(gl.VIEWPORT) as Int32Array,
    program: gl.getParameter(gl.CURRENT_PROGRAM) as WebGLProgram | null,
    vertexArray: gl.getParameter(gl.VERTEX_ARRAY_BINDING) as WebGLVertexArrayObject | null,
    activeTexture: gl.getParameter(gl.ACTIVE_TEXTURE) as number,
    textures: [],
  };
  saved.blendEnabled = gl.isEnabled(gl.BLEND);
  // From the client-side copy: getParameter of these waits for the GPU (glStateMirror.ts).
  if (s.blend) saved.blend = { ...mirroredState(gl).blend };
  saved.depthTest = gl.isEnabled(gl.DEPTH_TEST);
  if (s.depthTest) saved.depthFunc = mirroredState(gl).depthFunc;
  saved.cullFace = gl.isEnabled(gl.CULL_FACE);
  for (const unit of s.textureUnits) {
    gl.activeTexture(gl.TEXTURE0 + unit);
    saved.textures.push({
      unit,
      tex2d: gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null,
      cube: gl.getParameter(gl.TEXTURE_BINDING_CUBE_MAP) as WebGLTexture | null,
      array: gl.getParameter(gl.TEXTURE_BINDING_2D_ARRAY) as WebGLTexture | null,
    });
  }
  return saved;
}

function setEnabled(gl: WebGL2RenderingContext, cap: number, on: boolean): void {
  if (on) gl.enable(cap);
  else gl.disable(cap);
}

function apply(gl: WebGL2RenderingContext, s: PassState): void {
  setEnabled(gl, gl.BLEND, s.blend !== null);
  if (s.blend) {
    gl.blendEquationSeparate(s.blend.equationRgb, s.blend.equationAlpha);
    gl.blendFuncSeparate(s.blend.srcRgb, s.blend.dstRgb, s.blend.srcAlpha, s.blend.dstAlpha);
  }
  setEnabled(gl, gl.DEPTH_TEST, s.depthTest === true);
  if (s.depthTest) gl.depthFunc(gl.LEQUAL);
  setEnabled(gl, gl.CULL_FACE, s.cullFace === true);
}

function restore(gl: WebGL2RenderingContext, saved: SavedState): void {
  for (const t of saved.textures) {
    gl.activeTexture(gl.TEXTURE0 + t.unit);
    gl.bindTexture(gl.TEXTURE_2D, t.tex2d);
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, t.cube);
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, t.array);
  }
  gl.activeTexture(saved.activeTexture);
  setEnabled(gl, gl.BLEND, saved.blendEnabled === true);
  if (saved.blend) {
    gl.blendEquationSeparate(saved.blend.equationRgb, saved.blend.equationAlpha);
    gl.blendFuncSeparate(saved.blend.srcRgb, saved.blend.dstRgb, saved.blend.srcAlpha, saved.blend.dstAlpha);
  }
  setEnabled(gl, gl.DEPTH_TEST, saved.depthTest === true);
  if (saved.depthFunc !== undefined) gl.depthFunc(saved.depthFunc);
  setEnabled(gl, gl.CULL_FACE, saved.cullFace === true);
  gl.bindVertexArray(saved.vertexArray);
  gl.useProgram(saved.program);
  gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, saved.drawFramebuffer);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, saved.readFramebuffer);
  gl.viewport(saved.viewport[0]!, saved.viewport[1]!, saved.viewport[2]!, saved.viewport[3]!);
}

/** Runs a pass with its declared state set, then puts back exactly what it changed. */
export function withPassState<T>(gl: WebGL2RenderingContext, state: PassState, run: () => T): T {
  const saved = save(gl, state);
  apply(gl, state);
  try {
    return run();
  } finally {
    restore(gl, saved);
  }
}
