// GPU pass: renders a synthetic camera frame from an HDR panorama
// (shaders/passes/syntheticCamera.frag) into an RGBA8 target and reads it back.
// Inputs: the panorama (uploaded once), a planned frame, the camera settings.
// Output: RGBA8 pixels, row 0 at the top. Restores the GL state it changes.
import fullscreenVert from '../../../../shaders/passes/fullscreen.vert?raw';
import syntheticFrag from '../../../../shaders/passes/syntheticCamera.frag?raw';
import { S_CURVE } from '../../sources/synthetic/cameraResponse';
import type { Panorama } from '../../sources/synthetic/panorama';
import type { PlannedFrame } from '../../sources/synthetic/plan';
import { SENSOR } from '../../sources/synthetic/sensor';
import type { CpuRenderOptions } from '../../sources/synthetic/cpuRenderer';
import { FullscreenTriangle } from '../fullscreen';
import { Program } from '../program';

export class SyntheticCameraPass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;
  private readonly panorama: WebGLTexture;
  private readonly target: WebGLTexture;
  private readonly framebuffer: WebGLFramebuffer;
  private readonly readback: Uint8Array;
  private readonly flipped: Uint8Array;

  constructor(
    private readonly gl: WebGL2RenderingContext,
    private readonly pano: Panorama,
    readonly width: number,
    readonly height: number,
  ) {
    this.program = new Program(gl, fullscreenVert, syntheticFrag, 'syntheticCamera');
    this.triangle = new FullscreenTriangle(gl);
    this.panorama = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, this.panorama);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, pano.width, pano.height, 0, gl.RGBA, gl.FLOAT, pano.rgba);
    this.target = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, this.target);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, width, height);
    gl.bindTexture(gl.TEXTURE_2D, null);
    this.framebuffer = gl.createFramebuffer()!;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, this.target, 0);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    this.readback = new Uint8Array(width * height * 4);
    this.flipped = new Uint8Array(width * height * 4);
  }

  /** Renders and reads back; the returned array is reused by the next call. */
  render(frame: PlannedFrame, o: CpuRenderOptions): Uint8Array {
    const gl = this.gl;
    const previousFramebuffer = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const previousViewport = gl.getParameter(gl.VIEWPORT) as Int32Array;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
    gl.viewport(0, 0, this.width, this.height);
    const p = this.program;
    p.use();
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D, this.panorama);
    gl.uniform1i(p.uniform('uPanorama'), 0);
    gl.uniform2i(p.uniform('uPanoramaSize'), this.pano.width, this.pano.height);
    const k = o.intrinsics;
    gl.uniform4f(p.uniform('uIntrinsics'), k.fx, k.fy, k.cx, k.cy);
    gl.uniform2i(p.uniform('uImageSize'), this.width, this.height);
    gl.uniform4fv(p.uniform('uOrientation'), frame.truePose.orientation);
    gl.uniform1f(p.uniform('uGain'), frame.exposureSeconds * o.radianceScale * (frame.iso / 100));
    gl.uniform1f(p.uniform('uShotScale'), frame.iso / 100 / SENSOR.fullWell);
    gl.uniform1f(p.uniform('uReadNoise'), SENSOR.readNoise);
    gl.uniform1i(p.uniform('uResponse'), o.response === 'srgb' ? 0 : 1);
    gl.uniform2f(p.uniform('uSCurve'), S_CURVE.gamma, S_CURVE.contrast);
    gl.uniform1ui(p.uniform('uSeed'), o.seed >>> 0);
    gl.uniform1ui(p.uniform('uFrame'), frame.index >>> 0);
    gl.uniform1i(p.uniform('uNoise'), o.noise ? 1 : 0);
    this.triangle.draw();
    gl.pixelStorei(gl.PACK_ALIGNMENT, 4);
    gl.readPixels(0, 0, this.width, this.height, gl.RGBA, gl.UNSIGNED_BYTE, this.readback);
    gl.bindTexture(gl.TEXTURE_2D, null);
    gl.bindFramebuffer(gl.FRAMEBUFFER, previousFramebuffer);
    gl.viewport(previousViewport[0]!, previousViewport[1]!, previousViewport[2]!, previousViewport[3]!);
    // readPixels returns the bottom row first; frames are stored top row first.
    const row = this.width * 4;
    for (let y = 0; y < this.height; y++) this.flipped.set(this.readback.subarray((this.height - 1 - y) * row, (this.height - y) * row), y * row);
    return this.flipped;
  }

  dispose(): void {
    const gl = this.gl;
    this.program.dispose();
    this.triangle.dispose();
    gl.deleteTexture(this.panorama);
    gl.deleteTexture(this.target);
    gl.deleteFramebuffer(this.framebuffer);
  }
}
