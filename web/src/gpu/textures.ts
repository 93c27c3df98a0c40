// 2D textures the passes sample, made with their sampling parameters in one place; the
// texture binding is left as it was found.
import type { Panorama } from '../common/panorama';

/** A 2D texture (clamp to edge, `filter` for min and mag); `fill` runs while it is bound (texImage2D...). */
export function createTexture2D(gl: WebGL2RenderingContext, filter: number, fill: () => void = () => {}): WebGLTexture {
  const texture = gl.createTexture();
  if (!texture) throw new Error('could not create a texture (context lost?)');
  const previous = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, filter);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, filter);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  try {
    fill();
  } finally {
    gl.bindTexture(gl.TEXTURE_2D, previous);
  }
  return texture;
}

/** An equirectangular panorama as RGBA32F, NEAREST: shaders sample it by hand (equirect.glsl). */
export function createPanoramaTexture(gl: WebGL2RenderingContext, pano: Panorama): WebGLTexture {
  return createTexture2D(gl, gl.NEAREST, () => {
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, pano.width, pano.height, 0, gl.RGBA, gl.FLOAT, pano.rgba);
  });
}
