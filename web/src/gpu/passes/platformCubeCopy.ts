// GPU pass: the platform's reflection cube map (WebXR light estimation) copied into a
// cube of the capture's own, rotated into the capture's space
// (shaders/passes/platformCubeCopy.frag). The platform's texture belongs to the XR
// session and changes when it says (reflectionchange), so the hole fill reads the copy.
// A sampler object gives the read its filtering (LINEAR, level 0) without touching the
// platform's texture, whose own filters may ask for mips it does not have.
import frag from '../../../../shaders/passes/platformCubeCopy.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';

/** The copy's face size (texels): Chrome's cube is 16 per face; twice that keeps its bilinear detail. */
export const PLATFORM_CUBE_FACE_PX = 32;

export class PlatformCubeCopyPass extends FullscreenPass {
  private readonly sampler: WebGLSampler;

  constructor(gpu: GpuContext) {
    super(gpu, 'platformCubeCopy', frag, { blend: null, textureUnits: [0] });
    const gl = this.gl;
    this.sampler = gl.createSampler()!;
    gl.samplerParameteri(this.sampler, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    gl.samplerParameteri(this.sampler, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.samplerParameteri(this.sampler, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.samplerParameteri(this.sampler, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  }

  /** probeFromCapture: 3 x 3 rotation, column-major (capture-space direction -> probe space). */
  run(source: WebGLTexture, probeFromCapture: Float32Array, output: LayeredTarget): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, source, 'uSource');
      gl.bindSampler(0, this.sampler);
      gl.uniformMatrix3fv(p.uniform('uProbeFromCapture'), false, probeFromCapture);
      gl.uniform1f(p.uniform('uFaceSize'), output.size);
      this.drawFaces(output.framebuffers, output.size);
      gl.bindSampler(0, null);
    });
  }

  override dispose(): void {
    this.gl.deleteSampler(this.sampler);
  }
}
