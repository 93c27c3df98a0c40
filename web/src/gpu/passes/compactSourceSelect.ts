// GPU pass: compact sources, step 2 of 3 (shaders/passes/compactSourceSelect.frag): the
// brightest compact tiles as a probe's lights, COMPACT_SOURCE_COUNT x 2 RGBA32F
// (shaders/chunks/compactSources.glsl has the layout).
import frag from '../../../../shaders/passes/compactSourceSelect.frag?raw';
import { COMPACT_SOURCE_COUNT, COMPACT_SOURCE_MAX_SPREAD_TEXELS } from '../../common/compactSources';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { createFloatTarget2D } from '../targets';

/**
 * A probe's lights: the select pass's texture (the residual pass reads it) and the same
 * values in a uniform buffer, copied on the GPU (a pixel-pack readPixels into the buffer:
 * no CPU copy, no stall) because shading has no texture unit left for them.
 */
export interface CompactSources {
  texture: WebGLTexture;
  framebuffer: WebGLFramebuffer;
  buffer: WebGLBuffer;
}

export const COMPACT_SOURCES_BYTES = COMPACT_SOURCE_COUNT * 2 * 16 * 2;

export function createCompactSources(gl: WebGL2RenderingContext): CompactSources {
  const target = createFloatTarget2D(gl, COMPACT_SOURCE_COUNT, 2);
  const buffer = gl.createBuffer()!;
  gl.bindBuffer(gl.UNIFORM_BUFFER, buffer);
  gl.bufferData(gl.UNIFORM_BUFFER, COMPACT_SOURCE_COUNT * 2 * 16, gl.DYNAMIC_COPY);
  gl.bindBuffer(gl.UNIFORM_BUFFER, null);
  return { ...target, buffer };
}

export function disposeCompactSources(gl: WebGL2RenderingContext, s: CompactSources): void {
  gl.deleteTexture(s.texture);
  gl.deleteFramebuffer(s.framebuffer);
  gl.deleteBuffer(s.buffer);
}

/** The texture's values into the uniform buffer, on the GPU. */
function copyToBuffer(gl: WebGL2RenderingContext, s: CompactSources): void {
  const previous = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, s.framebuffer);
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, s.buffer);
  gl.readPixels(0, 0, COMPACT_SOURCE_COUNT, 2, gl.RGBA, gl.FLOAT, 0);
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, null);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previous);
}

/** No lights (the layout's end marker in every column): a lighting made without sources. */
export function clearCompactSources(gl: WebGL2RenderingContext, s: CompactSources): void {
  const previous = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
  gl.bindFramebuffer(gl.FRAMEBUFFER, s.framebuffer);
  gl.clearBufferfv(gl.COLOR, 0, [0, 0, 0, -1]);
  gl.bindFramebuffer(gl.FRAMEBUFFER, previous);
  copyToBuffer(gl, s);
}

export class CompactSourceSelectPass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'compactSourceSelect', frag, { blend: null, textureUnits: [0] });
  }

  /** Lights from `tiles` (CompactSourceTilesPass's output for a cube of face `size`) into `out`. */
  run(tiles: WebGLTexture, size: number, out: CompactSources): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_2D, tiles, 'uTiles');
      // A texel at the face centre subtends 2 / size radians.
      gl.uniform1f(p.uniform('uMaxSpread'), (COMPACT_SOURCE_MAX_SPREAD_TEXELS * 2) / size);
      gl.uniform1f(p.uniform('uTexelAngle'), 2 / size);
      this.drawInto(out.framebuffer, [0, 0, COMPACT_SOURCE_COUNT, 2]);
    });
    copyToBuffer(gl, out);
  }
}
