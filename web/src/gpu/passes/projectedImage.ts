// The input of the passes that project a camera image into cube faces (projectAccumulate,
// projectSdr): the image on the GPU with its pose, intrinsics and exposure, and the
// uniforms they share (image on unit 0, f^-1 on unit 1).
import type { Intrinsics, Pose } from '../../common/camera';
import type { Program } from '../program';

export interface ProjectedImage {
  /** RGBA8, row 0 = image top. */
  texture: WebGLTexture;
  worldFromCamera: Pose;
  /** Of this texture (pixels). */
  intrinsics: Intrinsics;
  /** Relative or absolute exposure time; 1 when nothing is known (relative radiance). */
  exposureSeconds: number;
}

export const PROJECTION_TEXTURE_UNITS = [0, 1] as const;

export function bindImageProjection(gl: WebGL2RenderingContext, p: Program, image: ProjectedImage, inverseResponse: WebGLTexture, faceSize: number): void {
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
