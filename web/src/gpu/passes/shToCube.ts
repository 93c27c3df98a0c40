// GPU pass: 9 SH radiance coefficients to a cube map (shaders/passes/shToCube.frag).
import frag from '../../../../shaders/passes/shToCube.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';

export class ShToCubePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'shToCube', frag, { blend: null, textureUnits: [] });
  }

  /** coefficients: 27 floats, RGB per coefficient, WebXR's order (the same as sh9.glsl's). */
  run(coefficients: ArrayLike<number>, target: LayeredTarget): void {
    if (coefficients.length < 27) throw new Error(`SH lighting needs 27 coefficients, got ${coefficients.length}`);
    const gl = this.gl;
    this.withState((p) => {
      gl.uniform3fv(p.uniform('uCoefficients'), Float32Array.from({ length: 27 }, (_, i) => coefficients[i]!));
      gl.uniform1f(p.uniform('uFaceSize'), target.size);
      this.drawFaces(target.framebuffers, target.size);
    });
  }
}
