// Render targets: six-layer 2D-array textures (one layer per cube face, read with
// texelFetch) and cube maps (sampled by direction), each with one framebuffer per face.
// The helpers leave the texture and framebuffer bindings as they found them.
import { CUBE_FACE_COUNT } from '../common/cubeFaces';

export const CUBE_FACES = CUBE_FACE_COUNT;

export interface LayeredTarget {
  texture: WebGLTexture;
  framebuffers: WebGLFramebuffer[];
  size: number;
  internalFormat: number;
  bytes: number;
}

function bytesPerTexel(gl: WebGL2RenderingContext, internalFormat: number): number {
  switch (internalFormat) {
    case gl.RGBA32F: return 16;
    case gl.RGBA16F: return 8;
    case gl.R32F: return 4;
    case gl.RGBA8: return 4;
    default: return 16;
  }
}

/**
 * The attachment kinds (kind and internal format) found complete once per context:
 * checkFramebufferStatus waits for the GPU process to run everything queued before it
 * (a capture-on replay made 235 such waits, one per face and level of each new target),
 * and whether a one-attachment framebuffer of a non-empty image is complete depends only
 * on the format being colour-renderable (OpenGL ES 3.0, section 4.4.4). So each kind is
 * checked on its first framebuffer, and a failed check is not remembered. A null kind
 * (an image whose size the caller chose, possibly 0 or over the limit) is always checked,
 * and a lost context forgets what it knew (a restore may come up on another backend).
 */
const completeKinds = new WeakMap<WebGL2RenderingContext, Set<string>>();

function knownComplete(gl: WebGL2RenderingContext): Set<string> {
  let known = completeKinds.get(gl);
  if (!known) {
    known = new Set();
    completeKinds.set(gl, known);
    (gl.canvas as EventTarget | null)?.addEventListener?.('webglcontextlost', () => completeKinds.get(gl)?.clear(), { capture: true });
  }
  return known;
}

function framebufferFor(gl: WebGL2RenderingContext, attach: () => void, label: string, kind: string | null): WebGLFramebuffer {
  const fb = gl.createFramebuffer();
  if (!fb) throw new Error(`${label}: could not create a framebuffer (context lost?)`);
  const previous = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
  gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  attach();
  const known = knownComplete(gl);
  const status = kind !== null && known.has(kind) ? gl.FRAMEBUFFER_COMPLETE : gl.checkFramebufferStatus(gl.FRAMEBUFFER);
  gl.bindFramebuffer(gl.FRAMEBUFFER, previous);
  if (status !== gl.FRAMEBUFFER_COMPLETE && !gl.isContextLost()) throw new Error(`${label}: framebuffer incomplete (0x${status.toString(16)})`);
  if (kind !== null && status === gl.FRAMEBUFFER_COMPLETE && !gl.isContextLost()) known.add(kind);
  return fb;
}

/** Runs `body` with `texture` bound to `target` on the active unit, then rebinds what was there. */
function withTexture(gl: WebGL2RenderingContext, target: number, binding: number, texture: WebGLTexture, body: () => void): void {
  const previous = gl.getParameter(binding) as WebGLTexture | null;
  gl.bindTexture(target, texture);
  try {
    body();
  } finally {
    gl.bindTexture(target, previous);
  }
}

export function createFaceArray(gl: WebGL2RenderingContext, size: number, internalFormat: number, label: string): LayeredTarget {
  const texture = gl.createTexture()!;
  withTexture(gl, gl.TEXTURE_2D_ARRAY, gl.TEXTURE_BINDING_2D_ARRAY, texture, () => {
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, 1, internalFormat, size, size, CUBE_FACES);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  });
  const framebuffers = Array.from({ length: CUBE_FACES }, (_, face) =>
    framebufferFor(gl, () => gl.framebufferTextureLayer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, texture, 0, face), `${label} face ${face}`, `array layer ${internalFormat}`),
  );
  return { texture, framebuffers, size, internalFormat, bytes: size * size * CUBE_FACES * bytesPerTexel(gl, internalFormat) };
}

/** A cube map with `levels` mips allocated (level 0 is rendered; the IBL pass fills the rest). */
export function createCubeTarget(gl: WebGL2RenderingContext, size: number, internalFormat: number, label: string, levels = 1): LayeredTarget {
  const texture = gl.createTexture()!;
  withTexture(gl, gl.TEXTURE_CUBE_MAP, gl.TEXTURE_BINDING_CUBE_MAP, texture, () => {
    gl.texStorage2D(gl.TEXTURE_CUBE_MAP, levels, internalFormat, size, size);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, levels > 1 ? gl.LINEAR_MIPMAP_LINEAR : gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  });
  const framebuffers = Array.from({ length: CUBE_FACES }, (_, face) =>
    framebufferFor(gl, () => gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, texture, 0), `${label} face ${face}`, `cube face ${internalFormat}`),
  );
  let bytes = 0;
  for (let l = 0; l < levels; l++) bytes += Math.max(1, size >> l) ** 2 * CUBE_FACES * bytesPerTexel(gl, internalFormat);
  return { texture, framebuffers, size, internalFormat, bytes };
}

/** Uploads six float RGBA faces into level 0 of a cube target. */
export function uploadCubeFaces(gl: WebGL2RenderingContext, target: LayeredTarget, faces: readonly Float32Array[]): void {
  withTexture(gl, gl.TEXTURE_CUBE_MAP, gl.TEXTURE_BINDING_CUBE_MAP, target.texture, () => {
    for (let f = 0; f < CUBE_FACES; f++) gl.texSubImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, 0, 0, target.size, target.size, gl.RGBA, gl.FLOAT, faces[f]!);
  });
}

/** Fills the mip chain of a cube texture from level 0 (generateMipmap's box filter). */
export function generateCubeMips(gl: WebGL2RenderingContext, texture: WebGLTexture): void {
  withTexture(gl, gl.TEXTURE_CUBE_MAP, gl.TEXTURE_BINDING_CUBE_MAP, texture, () => gl.generateMipmap(gl.TEXTURE_CUBE_MAP));
}

export function disposeTarget(gl: WebGL2RenderingContext, t: LayeredTarget): void {
  for (const fb of t.framebuffers) gl.deleteFramebuffer(fb);
  gl.deleteTexture(t.texture);
}

function readBound(gl: WebGL2RenderingContext, framebuffer: WebGLFramebuffer, width: number, height: number): Float32Array {
  const out = new Float32Array(width * height * 4);
  const previous = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, framebuffer);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, out);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previous);
  return out;
}

/** Reads one face as float RGBA (row 0 = face row 0). For tests, eval and debug only: it stalls. */
export function readFace(gl: WebGL2RenderingContext, t: LayeredTarget, face: number): Float32Array {
  return readBound(gl, t.framebuffers[face]!, t.size, t.size);
}

/** Reads all six faces of level 0 (tests, eval, CPU copies). */
export function readFaces(gl: WebGL2RenderingContext, t: LayeredTarget): Float32Array[] {
  return Array.from({ length: CUBE_FACES }, (_, f) => readFace(gl, t, f));
}

/** Reads mip `level` of one face of a cube texture as float RGBA. Tests and eval only. */
export function readCubeLevel(gl: WebGL2RenderingContext, texture: WebGLTexture, face: number, level: number, size: number): Float32Array {
  const fb = gl.createFramebuffer()!;
  const previous = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, fb);
  gl.framebufferTexture2D(gl.READ_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, texture, level);
  const out = new Float32Array(size * size * 4);
  gl.readPixels(0, 0, size, size, gl.RGBA, gl.FLOAT, out);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previous);
  gl.deleteFramebuffer(fb);
  return out;
}

/** A small RGBA32F 2D render target (coefficients, sums, lookup tables) and its framebuffer. */
export function createFloatTarget2D(gl: WebGL2RenderingContext, width: number, height: number, filter: number = gl.NEAREST): { texture: WebGLTexture; framebuffer: WebGLFramebuffer } {
  const texture = gl.createTexture()!;
  withTexture(gl, gl.TEXTURE_2D, gl.TEXTURE_BINDING_2D, texture, () => {
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, width, height);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, filter);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, filter);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  });
  const framebuffer = framebufferFor(gl, () => gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0), `float target ${width}x${height}`, null);
  return { texture, framebuffer };
}

/**
 * A 2D array of depth layers for shadow maps (DEPTH_COMPONENT24, comparison sampling with
 * LINEAR: 2 x 2 filtering), a depth-only framebuffer per layer.
 */
export function createShadowMapArray(gl: WebGL2RenderingContext, size: number, layers: number, label: string): { texture: WebGLTexture; framebuffers: WebGLFramebuffer[]; size: number; layers: number } {
  const texture = gl.createTexture()!;
  withTexture(gl, gl.TEXTURE_2D_ARRAY, gl.TEXTURE_BINDING_2D_ARRAY, texture, () => {
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, 1, gl.DEPTH_COMPONENT24, size, size, layers);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_COMPARE_MODE, gl.COMPARE_REF_TO_TEXTURE);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_COMPARE_FUNC, gl.LEQUAL);
  });
  const framebuffers = Array.from({ length: layers }, (_, layer) =>
    framebufferFor(gl, () => gl.framebufferTextureLayer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, texture, 0, layer), `${label} layer ${layer}`, 'depth array layer'),
  );
  return { texture, framebuffers, size, layers };
}

/** A cube with a mip chain and a framebuffer per level and face (the hole fill's push). */
export interface MipChainTarget {
  texture: WebGLTexture;
  /** framebuffers[level][face] */
  framebuffers: WebGLFramebuffer[][];
  /** Face size of level 0. */
  size: number;
  levels: number;
  bytes: number;
}

/**
 * A cube with `levels` mips, sampled by direction at its base level (linear, seamless,
 * no mip filtering): a pass picks the level it reads by setting the base level
 * (useLevels), so it can render the next level of the same texture.
 */
export function createCubeMipChain(gl: WebGL2RenderingContext, size: number, levels: number, internalFormat: number, label: string): MipChainTarget {
  const texture = gl.createTexture()!;
  withTexture(gl, gl.TEXTURE_CUBE_MAP, gl.TEXTURE_BINDING_CUBE_MAP, texture, () => {
    gl.texStorage2D(gl.TEXTURE_CUBE_MAP, levels, internalFormat, size, size);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  });
  const framebuffers = Array.from({ length: levels }, (_, level) =>
    Array.from({ length: CUBE_FACES }, (_, face) =>
      framebufferFor(gl, () => gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, texture, level), `${label} level ${level} face ${face}`, `cube face ${internalFormat}`),
    ),
  );
  let bytes = 0;
  for (let l = 0; l < levels; l++) bytes += Math.max(1, size >> l) ** 2 * CUBE_FACES * bytesPerTexel(gl, internalFormat);
  return { texture, framebuffers, size, levels, bytes };
}

/** Sets the levels the texture bound to `target` on the active unit samples: [base, max]. */
export function useLevels(gl: WebGL2RenderingContext, target: number, base: number, max: number): void {
  gl.texParameteri(target, gl.TEXTURE_BASE_LEVEL, base);
  gl.texParameteri(target, gl.TEXTURE_MAX_LEVEL, max);
}

export function disposeMipChain(gl: WebGL2RenderingContext, t: MipChainTarget): void {
  for (const level of t.framebuffers) for (const fb of level) gl.deleteFramebuffer(fb);
  gl.deleteTexture(t.texture);
}

/** An RGBA8-or-other renderbuffer of width x height and a framebuffer drawing into it (bindings left as found). */
export function createRenderbufferTarget(gl: WebGL2RenderingContext, width: number, height: number, internalFormat: number): { renderbuffer: WebGLRenderbuffer; framebuffer: WebGLFramebuffer } {
  const renderbuffer = gl.createRenderbuffer()!;
  const previousRb = gl.getParameter(gl.RENDERBUFFER_BINDING) as WebGLRenderbuffer | null;
  gl.bindRenderbuffer(gl.RENDERBUFFER, renderbuffer);
  gl.renderbufferStorage(gl.RENDERBUFFER, internalFormat, width, height);
  gl.bindRenderbuffer(gl.RENDERBUFFER, previousRb);
  const framebuffer = framebufferFor(gl, () => gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, renderbuffer), `renderbuffer ${width}x${height}`, null);
  return { renderbuffer, framebuffer };
}
