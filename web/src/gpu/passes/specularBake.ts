// GPU pass: a prefiltered specular level with the compact sources added back at its
// roughness (shaders/passes/specularBake.frag), for the exports: a cube any renderer
// can read without lumicap's lights.
import frag from '../../../../shaders/passes/specularBake.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';
import type { CompactSources } from './compactSourceSelect';

export class SpecularBakePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'specularBake', frag, { blend: null, textureUnits: [0] });
  }

  /** Level `level` (perceptual roughness `roughness`) of `specular` plus `sources` into `out` (a cube of that level's size). */
  run(specular: WebGLTexture, level: number, roughness: number, sources: CompactSources, out: LayeredTarget): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, specular, 'uSpecular');
      p.bindUniformBlock('CompactSources', 0);
      gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, sources.buffer);
      gl.uniform1f(p.uniform('uLevel'), level);
      gl.uniform1f(p.uniform('uRoughness'), roughness);
      gl.uniform1f(p.uniform('uFaceSize'), out.size);
      this.drawFaces(out.framebuffers, out.size);
      gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, null);
    });
  }
}
