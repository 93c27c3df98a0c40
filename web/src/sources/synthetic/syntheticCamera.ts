// GPU pass of the synthetic source: renders a synthetic camera frame from an HDR
// panorama (shaders/passes/syntheticCamera.frag) into an RGBA8 target and reads it back.
// Inputs: the panorama (uploaded once), a planned frame, the camera settings.
// Output: RGBA8 pixels, row 0 at the top.
import frag from '../../../../shaders/passes/syntheticCamera.frag?raw';
import type { Panorama } from '../../common/panorama';
import { FullscreenPass } from '../../gpu/fullscreenPass';
import type { GpuContext } from '../../gpu/gpuContext';
import { createPanoramaTexture } from '../../gpu/textures';
import { type ChannelCurve, RESPONSE_CURVES } from '../../common/cameraResponse';
import type { CpuRenderOptions } from './cpuRenderer';
import type { PlannedFrame } from './plan';
import { SENSOR } from './sensor';

const curveKind = (c: ChannelCurve) => (c.kind === 'srgb' ? 0 : c.kind === 's-curve' ? 1 : 2);
const curveParams = (c: ChannelCurve): [number, number] => (c.kind === 's-curve' ? [c.gamma, c.contrast] : c.kind === 'shoulder' ? [c.k, 0] : [0, 0]);

export class SyntheticCameraPass extends FullscreenPass {
  private readonly panorama: WebGLTexture;
  private readonly target: WebGLTexture;
  private readonly framebuffer: WebGLFramebuffer;
  private readonly readback: Uint8Array;
  private readonly flipped: Uint8Array;

  constructor(
    gpu: GpuContext,
    private readonly pano: Panorama,
    readonly width: number,
    readonly height: number,
  ) {
    super(gpu, 'syntheticCamera', frag, { blend: null, textureUnits: [0] });
    const gl = this.gl;
    const previousTexture = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
    const previousFramebuffer = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    this.panorama = createPanoramaTexture(gl, pano);
    this.target = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, this.target);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, width, height);
    gl.bindTexture(gl.TEXTURE_2D, previousTexture);
    this.framebuffer = gl.createFramebuffer()!;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, this.target, 0);
    gl.bindFramebuffer(gl.FRAMEBUFFER, previousFramebuffer);
    this.readback = new Uint8Array(width * height * 4);
    this.flipped = new Uint8Array(width * height * 4);
  }

  /** Renders and reads back; the returned array is reused by the next call. */
  render(frame: PlannedFrame, o: CpuRenderOptions): Uint8Array {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_2D, this.panorama, 'uPanorama');
      gl.uniform2i(p.uniform('uPanoramaSize'), this.pano.width, this.pano.height);
      const k = o.intrinsics;
      gl.uniform4f(p.uniform('uIntrinsics'), k.fx, k.fy, k.cx, k.cy);
      gl.uniform2i(p.uniform('uImageSize'), this.width, this.height);
      gl.uniform4fv(p.uniform('uOrientation'), frame.truePose.orientation);
      gl.uniform1f(p.uniform('uGain'), frame.exposureSeconds * o.radianceScale * (frame.iso / 100));
      gl.uniform1f(p.uniform('uShotScale'), frame.iso / 100 / SENSOR.fullWell);
      gl.uniform1f(p.uniform('uReadNoise'), SENSOR.readNoise);
      const curves = RESPONSE_CURVES[o.response];
      gl.uniform3iv(p.uniform('uCurveKind'), curves.map(curveKind));
      gl.uniform2fv(p.uniform('uCurveParams'), curves.flatMap(curveParams));
      gl.uniform1ui(p.uniform('uSeed'), o.seed >>> 0);
      gl.uniform1ui(p.uniform('uFrame'), frame.index >>> 0);
      gl.uniform1i(p.uniform('uNoise'), o.noise ? 1 : 0);
      this.drawInto(this.framebuffer, [0, 0, this.width, this.height]);
      gl.pixelStorei(gl.PACK_ALIGNMENT, 4);
      gl.readPixels(0, 0, this.width, this.height, gl.RGBA, gl.UNSIGNED_BYTE, this.readback);
    });
    // readPixels returns the bottom row first; frames are stored top row first.
    const row = this.width * 4;
    for (let y = 0; y < this.height; y++) this.flipped.set(this.readback.subarray((this.height - 1 - y) * row, (this.height - y) * row), y * row);
    return this.flipped;
  }

  override dispose(): void {
    const gl = this.gl;
    gl.deleteTexture(this.panorama);
    gl.deleteTexture(this.target);
    gl.deleteFramebuffer(this.framebuffer);
  }
}
