// GPU pass: an equirectangular HDR panorama to a cube map by area integration
// (shaders/passes/equirectToCube.frag): the cube holds the panorama's energy.
import frag from '../../../../shaders/passes/equirectToCube.frag?raw';
import type { Panorama } from '../../common/panorama';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';
import { createPanoramaTexture } from '../textures';

/**
 * Integration points per texel side: at most half a panorama pixel apart at the face
 * centre (where a texel is widest: 2 / n radians; a panorama pixel is 2 pi / W), so every
 * panorama pixel is read about 4 times or more; capped at 32 (a 16-px cube from a 1k
 * panorama needs 21).
 */
export function equirectSubsamples(panoramaWidth: number, faceSize: number): number {
  return Math.min(32, Math.max(1, Math.ceil((2 * 2 * panoramaWidth) / (2 * Math.PI * faceSize))));
}

export class EquirectToCubePass extends FullscreenPass {
  private readonly panorama: WebGLTexture;

  constructor(
    gpu: GpuContext,
    private readonly pano: Panorama,
  ) {
    super(gpu, 'equirectToCube', frag, { blend: null, textureUnits: [0] });
    this.panorama = createPanoramaTexture(this.gl, pano);
  }

  /**
   * Renders into every face of target (a cube or face array), radiance x scale. 'area':
   * each texel the panorama's mean over it (the ground truth, the IBL's input); 'point':
   * the panorama at the texel's centre, which is what the capture's projection measures
   * (it reads each camera image at texel centres), for tests of the accumulation itself.
   */
  run(target: LayeredTarget, scale = 1, sampling: 'area' | 'point' = 'area'): void {
    const subsamples = sampling === 'area' ? equirectSubsamples(this.pano.width, target.size) : 1;
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_2D, this.panorama, 'uPanorama');
      gl.uniform2i(p.uniform('uPanoramaSize'), this.pano.width, this.pano.height);
      gl.uniform1f(p.uniform('uFaceSize'), target.size);
      gl.uniform1f(p.uniform('uScale'), scale);
      gl.uniform1i(p.uniform('uSubsamples'), subsamples);
      this.drawFaces(target.framebuffers, target.size);
    });
  }

  override dispose(): void {
    this.gl.deleteTexture(this.panorama);
  }
}
