// A client-side copy of the GL state that WebGL in Chromium can only read with a round
// trip to the GPU process: the blend equations and factors, the depth function and the
// clear colour (gpu/command_buffer/client/gles2_implementation.cc, GetHelper, lists them
// as "non-cached"). Each such getParameter waits until the GPU process has run every
// command queued before it; passState.ts saved the blend state on every pass, so a
// capture-on replay spent 18 s of its main thread in 3438 of these waits (a Chromium
// trace of `npm run bench -- --only copies`, SwiftShader). Bindings, the viewport,
// enables and the active unit are cached by Blink or the command-buffer client already.
//
// How it stays true: the context's own setters are wrapped on the instance, so every
// caller that goes through this context object (our passes, the app, live AR's layer
// code, a test, three.js sharing the context) updates the copy; the first read queries
// the real values once. A call the copy cannot follow exactly (an argument outside the
// core WebGL 2 enums, as an extension's factor, a constant-colour/constant-alpha pair that
// WebGL refuses, a clear colour outside 0..1 or not finite) marks it stale instead, and
// the next read queries again: one round trip after an unusual call, never a wrong value.
// A lost context resets GL state, so loss (its event, or isContextLost seen) marks it
// stale too. Not followed: OES_draw_buffers_indexed's per-buffer blend setters (lumicap
// does not use them; a host that does should not share the context with passes).

/** Blend equations and factors (also what a pass declares, passState.ts). */
export interface BlendState {
  equationRgb: number;
  equationAlpha: number;
  srcRgb: number;
  dstRgb: number;
  srcAlpha: number;
  dstAlpha: number;
}

export interface MirroredState {
  blend: BlendState;
  depthFunc: number;
  /** As last set (clearColor's arguments) or as queried. */
  clearColor: [number, number, number, number];
}

interface Mirror {
  state: MirroredState;
  /** The copy must be queried from the context before it is read (never read yet, or the context was lost since). */
  stale: boolean;
}

const mirrors = new WeakMap<WebGL2RenderingContext, Mirror>();

/** GL's initial values (OpenGL ES 3.0, tables 6.13 and 6.16): what a lost context reads as. */
function defaults(gl: WebGL2RenderingContext): MirroredState {
  return {
    blend: { equationRgb: gl.FUNC_ADD, equationAlpha: gl.FUNC_ADD, srcRgb: gl.ONE, dstRgb: gl.ZERO, srcAlpha: gl.ONE, dstAlpha: gl.ZERO },
    depthFunc: gl.LESS,
    clearColor: [0, 0, 0, 0],
  };
}

function query(gl: WebGL2RenderingContext): MirroredState | null {
  if (gl.isContextLost()) return null;
  const colour = gl.getParameter(gl.COLOR_CLEAR_VALUE) as Float32Array | null;
  if (!colour) return null;
  return {
    blend: {
      equationRgb: gl.getParameter(gl.BLEND_EQUATION_RGB) as number,
      equationAlpha: gl.getParameter(gl.BLEND_EQUATION_ALPHA) as number,
      srcRgb: gl.getParameter(gl.BLEND_SRC_RGB) as number,
      dstRgb: gl.getParameter(gl.BLEND_DST_RGB) as number,
      srcAlpha: gl.getParameter(gl.BLEND_SRC_ALPHA) as number,
      dstAlpha: gl.getParameter(gl.BLEND_DST_ALPHA) as number,
    },
    depthFunc: gl.getParameter(gl.DEPTH_FUNC) as number,
    clearColor: [colour[0]!, colour[1]!, colour[2]!, colour[3]!],
  };
}

/** The enums each setter accepts (WebGL 2): a call with another value is refused (a GL error) or an extension's, so the copy leaves it to a query. */
function enumSets(gl: WebGL2RenderingContext) {
  const equations = new Set<number>([gl.FUNC_ADD, gl.FUNC_SUBTRACT, gl.FUNC_REVERSE_SUBTRACT, gl.MIN, gl.MAX]);
  // SRC_ALPHA_SATURATE too, as a destination as well (WebGL 2 follows OpenGL ES 3.0 here;
  // e2e/gl-state.spec.ts checks each choice against the context).
  const factors = new Set<number>([
    gl.ZERO, gl.ONE, gl.SRC_COLOR, gl.ONE_MINUS_SRC_COLOR, gl.DST_COLOR, gl.ONE_MINUS_DST_COLOR, gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA,
    gl.DST_ALPHA, gl.ONE_MINUS_DST_ALPHA, gl.CONSTANT_COLOR, gl.ONE_MINUS_CONSTANT_COLOR, gl.CONSTANT_ALPHA, gl.ONE_MINUS_CONSTANT_ALPHA, gl.SRC_ALPHA_SATURATE,
  ]);
  const depthFuncs = new Set<number>([gl.NEVER, gl.LESS, gl.EQUAL, gl.LEQUAL, gl.GREATER, gl.NOTEQUAL, gl.GEQUAL, gl.ALWAYS]);
  return { equations, factors, depthFuncs };
}

function install(gl: WebGL2RenderingContext): Mirror {
  const mirror: Mirror = { state: defaults(gl), stale: true };
  const { equations, factors, depthFuncs } = enumSets(gl);
  // The copy changes after the real call, for values it knows the call accepts; anything
  // else marks it stale. WebGL also refuses a constant colour factor paired with a
  // constant alpha one on the RGB factors (WebGL 1.0 spec, section 6.13: INVALID_OPERATION).
  const constantPair = (a: number, b: number) =>
    ((a === gl.CONSTANT_COLOR || a === gl.ONE_MINUS_CONSTANT_COLOR) && (b === gl.CONSTANT_ALPHA || b === gl.ONE_MINUS_CONSTANT_ALPHA)) ||
    ((a === gl.CONSTANT_ALPHA || a === gl.ONE_MINUS_CONSTANT_ALPHA) && (b === gl.CONSTANT_COLOR || b === gl.ONE_MINUS_CONSTANT_COLOR));
  const b = () => mirror.state.blend;
  const wrap = <K extends 'blendEquation' | 'blendEquationSeparate' | 'blendFunc' | 'blendFuncSeparate' | 'depthFunc' | 'clearColor'>(name: K, after: (...args: Parameters<WebGL2RenderingContext[K]>) => void) => {
    const original = gl[name].bind(gl) as (...args: Parameters<WebGL2RenderingContext[K]>) => void;
    Object.defineProperty(gl, name, {
      configurable: true,
      writable: true,
      value: (...args: Parameters<WebGL2RenderingContext[K]>) => {
        original(...args);
        if (gl.isContextLost()) mirror.stale = true; // the restore starts from GL's defaults
        else if (!mirror.stale) after(...args);
      },
    });
  };
  const unsure = () => (mirror.stale = true);
  const known = (set: Set<number>, ...values: number[]) => values.every((v) => typeof v === 'number' && set.has(v));
  wrap('blendEquation', (mode) => {
    if (known(equations, mode)) b().equationRgb = b().equationAlpha = mode;
    else unsure();
  });
  wrap('blendEquationSeparate', (rgb, alpha) => {
    if (known(equations, rgb, alpha)) (b().equationRgb = rgb), (b().equationAlpha = alpha);
    else unsure();
  });
  wrap('blendFunc', (src, dst) => {
    if (known(factors, src, dst) && !constantPair(src, dst)) (b().srcRgb = b().srcAlpha = src), (b().dstRgb = b().dstAlpha = dst);
    else unsure();
  });
  wrap('blendFuncSeparate', (srcRgb, dstRgb, srcAlpha, dstAlpha) => {
    if (known(factors, srcRgb, dstRgb, srcAlpha, dstAlpha) && !constantPair(srcRgb, dstRgb)) Object.assign(b(), { srcRgb, dstRgb, srcAlpha, dstAlpha });
    else unsure();
  });
  wrap('depthFunc', (func) => {
    if (known(depthFuncs, func)) mirror.state.depthFunc = func;
    else unsure();
  });
  wrap('clearColor', (...rgba) => {
    // Stored as the context stores it (float32); other values are left to a query.
    if (rgba.every((v) => typeof v === 'number' && v >= 0 && v <= 1)) mirror.state.clearColor = rgba.map((v) => Math.fround(v)) as MirroredState['clearColor'];
    else unsure();
  });
  const canvas = gl.canvas as EventTarget | null;
  // Capture phase: a host's listener stopping the event's propagation cannot hide it.
  canvas?.addEventListener?.('webglcontextlost', unsure, { capture: true });
  mirrors.set(gl, mirror);
  return mirror;
}

/**
 * The context's blend state, depth function and clear colour without a GPU round trip
 * (after the first read, and the first after a restore). Read-only: set them on the context.
 */
export function mirroredState(gl: WebGL2RenderingContext): Readonly<MirroredState> {
  const mirror = mirrors.get(gl) ?? install(gl);
  if (gl.isContextLost()) mirror.stale = true;
  if (mirror.stale) {
    const q = query(gl);
    if (!q) return defaults(gl); // lost: nothing to save, and a restore starts from the defaults
    mirror.state = q;
    mirror.stale = false;
  }
  return mirror.state;
}
