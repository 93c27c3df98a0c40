// GPU pass: an equirectangular HDR panorama to a cube map (shaders/passes/equirectToCube.frag).
import frag from '../../../../shaders/passes/equirectToCube.frag?raw';
import type { Panorama } from '../../common/panorama';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';
import { createPanoramaTexture } from '../textures';

export class EquirectToCubePass extends FullscreenPass {
  private readonly panorama: WebGLTexture;

  constructor(
    gpu: GpuContext,
    private readonly pano: Panorama,
  ) {
    super(gpu, 'equirectToCube', frag, { blend: null, textureUnits: [0] });
    this.panorama = createPanoramaTexture(this.gl, pano);
  }

  /** Renders into every face of target (a cube or face array), radiance x scale. */
  run(target: LayeredTarget, scale = 1): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_2D, this.panorama, 'uPanorama');
      gl.uniform2i(p.uniform('uPanoramaSize'), this.pano.width, this.pano.height);
      gl.uniform1f(p.uniform('uFaceSize'), target.size);
      gl.uniform1f(p.uniform('uScale'), scale);
      this.drawFaces(target.framebuffers, target.size);
    });
  }

  override dispose(): void {
    this.gl.deleteTexture(this.panorama);
  }
}
