// The inverse camera response f^-1 as a 256 x 1 RGBA32F lookup texture (thesis listing
// 4.2): from the session's table or named curve, or sRGB until calibration exists; and
// the forward response f per channel, so the rendered object goes through the camera's
// own curve.
import { inverseResponseTables } from '../common/cameraResponse';
import { createTexture2D } from '../gpu/textures';
import type { CameraResponse } from '../sources/sessionSchema';

export function inverseResponseChannels(response: CameraResponse | null): { r: number[]; g: number[]; b: number[] } {
  if (response?.kind === 'table') return response.inverse;
  return inverseResponseTables(response?.kind === 'named' ? response.name : 'srgb');
}

export function createInverseResponseTexture(gl: WebGL2RenderingContext, response: CameraResponse | null): WebGLTexture {
  const tex = createTexture2D(gl, gl.NEAREST);
  updateInverseResponseTexture(gl, tex, response);
  return tex;
}

/** Writes a new f^-1 into the lookup (the self-calibrated response after a solve). */
export function updateInverseResponseTexture(gl: WebGL2RenderingContext, tex: WebGLTexture, response: CameraResponse | null): void {
  const c = inverseResponseChannels(response);
  const data = new Float32Array(256 * 4);
  for (let i = 0; i < 256; i++) data.set([c.r[i]!, c.g[i]!, c.b[i]!, 1], i * 4);
  const previous = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 256, 1, 0, gl.RGBA, gl.FLOAT, data);
  gl.bindTexture(gl.TEXTURE_2D, previous);
}

/** The forward response f of one channel (linear exposure in [0, 1] -> pixel value) at `size` points, by inverting the monotonic f^-1 table. */
export function forwardResponseTable(inverse: readonly number[], size = 1024): Float32Array {
  const out = new Float32Array(size);
  let k = 0;
  for (let i = 0; i < size; i++) {
    const x = (i + 0.5) / size;
    while (k < 254 && inverse[k + 1]! < x) k++;
    const a = inverse[k]!;
    const b = inverse[k + 1]!;
    const t = b > a ? Math.min(1, Math.max(0, (x - a) / (b - a))) : 0;
    out[i] = (k + t) / 255;
  }
  return out;
}

/** f per channel as a 1024 x 1 RGBA32F lookup (R, G, B curves; linear filtering). */
export function createForwardResponseTexture(gl: WebGL2RenderingContext, response: CameraResponse | null): WebGLTexture {
  const c = inverseResponseChannels(response);
  const [r, g, b] = [c.r, c.g, c.b].map((inverse) => forwardResponseTable(inverse));
  const data = new Float32Array(1024 * 4);
  for (let i = 0; i < 1024; i++) data.set([r![i]!, g![i]!, b![i]!, 1], i * 4);
  return createTexture2D(gl, gl.LINEAR, () => gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 1024, 1, 0, gl.RGBA, gl.FLOAT, data));
}
