// A read-back that does not stall the frame that asks for it: readPixels of one or more
// framebuffer rectangles into one pixel-pack buffer, then a fence (WebGL 2, ES 3.0
// sections 4.3.2 and 5.2). The bytes are taken later with one getBufferSubData, which
// waits only if the GPU has not yet passed the fence. Rectangles are read as float RGBA
// (exact for RGBA16F and RGBA32F attachments, the read every WebGL 2 float target allows).

import { CUBE_FACES, type LayeredTarget } from './targets';

export interface ReadRect {
  framebuffer: WebGLFramebuffer;
  width: number;
  height: number;
}

export interface FencedRead {
  /** The pixel buffer and fence until collected or discarded (then null). */
  buffer: WebGLBuffer | null;
  fence: WebGLSync | null;
  /** Float count of each rectangle, in request order. */
  readonly floats: readonly number[];
}

/** Queues the reads of `rects` (rows bottom-up, as readPixels gives) and a fence after them. */
export function requestFencedRead(gl: WebGL2RenderingContext, rects: readonly ReadRect[]): FencedRead {
  const floats = rects.map((r) => r.width * r.height * 4);
  const previousRead = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
  const previousPack = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
  const buffer = gl.createBuffer()!;
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, buffer);
  gl.bufferData(gl.PIXEL_PACK_BUFFER, 4 * floats.reduce((a, b) => a + b, 0), gl.STREAM_READ);
  let offsetBytes = 0;
  rects.forEach((r, k) => {
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, r.framebuffer);
    gl.readPixels(0, 0, r.width, r.height, gl.RGBA, gl.FLOAT, offsetBytes);
    offsetBytes += 4 * floats[k]!;
  });
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, previousPack);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previousRead);
  const fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0)!;
  gl.flush(); // so the fence can pass without waiting for the next frame's commands
  return { buffer, fence, floats };
}

/** Whether the GPU has passed the read's fence (collecting then does not wait for it). */
export function fencePassed(gl: WebGL2RenderingContext, r: FencedRead): boolean {
  return r.fence !== null && gl.getSyncParameter(r.fence, gl.SYNC_STATUS) === gl.SIGNALED;
}

/** The rectangles' floats, in request order (one getBufferSubData; waits if the fence has not passed). Frees the buffer. */
export function collectFencedRead(gl: WebGL2RenderingContext, r: FencedRead): Float32Array[] {
  if (!r.buffer) throw new Error('collectFencedRead: the read was already collected or discarded');
  const all = new Float32Array(r.floats.reduce((a, b) => a + b, 0));
  const previousPack = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, r.buffer);
  gl.getBufferSubData(gl.PIXEL_PACK_BUFFER, 0, all);
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, previousPack);
  discardFencedRead(gl, r);
  let at = 0;
  return r.floats.map((n) => all.subarray(at, (at += n)));
}

/** Frees the read's buffer and fence without reading (a dropped build; harmless twice). */
export function discardFencedRead(gl: WebGL2RenderingContext, r: FencedRead): void {
  if (r.fence) gl.deleteSync(r.fence);
  if (r.buffer) gl.deleteBuffer(r.buffer);
  r.fence = null;
  r.buffer = null;
}

/** Level 0 of each face (or layer) of a target, as read rectangles. */
export function faceReadRects(t: LayeredTarget): ReadRect[] {
  return t.framebuffers.slice(0, CUBE_FACES).map((framebuffer) => ({ framebuffer, width: t.size, height: t.size }));
}
