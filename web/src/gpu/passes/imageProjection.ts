// Uniforms shared by the passes that project a stored camera image into cube faces
// (projectAccumulate, projectSdr): the image, f^-1, its pose, intrinsics and exposure,
// on texture units 0 and 1.
import type { StoredImage } from '../../capture/imageStore';
import type { Program } from '../program';

export function bindImageProjection(gl: WebGL2RenderingContext, p: Program, image: StoredImage, inverseResponse: WebGLTexture, faceSize: number): void {
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D, image.texture);
  gl.uniform1i(p.uniform('uImage'), 0);
  gl.activeTexture(gl.TEXTURE1);
  gl.bindTexture(gl.TEXTURE_2D, inverseResponse);
  gl.uniform1i(p.uniform('uInverseResponse'), 1);
  gl.uniform1f(p.uniform('uFaceSize'), faceSize);
  const q = image.worldFromCamera.orientation;
  gl.uniform4f(p.uniform('uCameraFromWorld'), -q[0], -q[1], -q[2], q[3]);
  const k = image.intrinsics;
  gl.uniform4f(p.uniform('uIntrinsics'), k.fx, k.fy, k.cx, k.cy);
  gl.uniform2f(p.uniform('uImageSize'), k.width, k.height);
  gl.uniform1f(p.uniform('uExposureSeconds'), image.exposureSeconds);
}

export function unbindImageProjection(gl: WebGL2RenderingContext): void {
  gl.activeTexture(gl.TEXTURE1);
  gl.bindTexture(gl.TEXTURE_2D, null);
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D, null);
}
