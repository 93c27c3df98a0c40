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
