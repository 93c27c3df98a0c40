// The inverse camera response f^-1 as a 256 x 1 RGBA32F lookup texture (thesis listing
// 4.2): from the session's table or named curve, or sRGB until calibration exists.
import type { CameraResponse } from '../sources/sessionSchema';
import { inverseResponseTable } from '../sources/synthetic/cameraResponse';

export function inverseResponseChannels(response: CameraResponse | null): { r: number[]; g: number[]; b: number[] } {
  if (response?.kind === 'table') return response.inverse;
  const t = inverseResponseTable(response?.kind === 'named' ? response.name : 'srgb');
  return { r: t, g: t, b: t };
}

export function createInverseResponseTexture(gl: WebGL2RenderingContext, response: CameraResponse | null): WebGLTexture {
  const c = inverseResponseChannels(response);
  const data = new Float32Array(256 * 4);
  for (let i = 0; i < 256; i++) data.set([c.r[i]!, c.g[i]!, c.b[i]!, 1], i * 4);
  const tex = gl.createTexture()!;
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 256, 1, 0, gl.RGBA, gl.FLOAT, data);
  gl.bindTexture(gl.TEXTURE_2D, null);
  return tex;
}

/**
 * The forward response f (linear exposure in [0, 1] -> pixel value) as a 1024 x 1 R32F
 * lookup, by inverting the monotonic f^-1 table: the rendered object goes through the
 * same output transform as the camera image.
 */
export function forwardResponseTable(response: CameraResponse | null, size = 1024): Float32Array {
  const c = inverseResponseChannels(response);
  // Luminance-weighted single curve: the three channels' curves are equal for our sources.
  const inv = c.g;
  const out = new Float32Array(size);
  let k = 0;
  for (let i = 0; i < size; i++) {
    const x = (i + 0.5) / size;
    while (k < 254 && inv[k + 1]! < x) k++;
    const a = inv[k]!;
    const b = inv[k + 1]!;
    const t = b > a ? Math.min(1, Math.max(0, (x - a) / (b - a))) : 0;
    out[i] = (k + t) / 255;
  }
  return out;
}

export function createForwardResponseTexture(gl: WebGL2RenderingContext, response: CameraResponse | null): WebGLTexture {
  const tex = gl.createTexture()!;
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.R32F, 1024, 1, 0, gl.RED, gl.FLOAT, forwardResponseTable(response));
  gl.bindTexture(gl.TEXTURE_2D, null);
  return tex;
}
