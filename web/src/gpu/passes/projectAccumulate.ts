// GPU pass: accumulates one stored image into the six faces of a probe's HDR
// accumulation targets (shaders/passes/projectAccumulate.frag), with additive
// blending on two targets at once (MRT): RGBA32F accumulation and RGBA32F falloff +
// per-channel weight sums (float blending needs EXT_float_blend).
import fullscreenVert from '../../../../shaders/passes/fullscreen.vert?raw';
import frag from '../../../../shaders/passes/projectAccumulate.frag?raw';
import { FullscreenTriangle } from '../fullscreen';
import { Program } from '../program';
import { bindImageProjection, unbindImageProjection } from './imageProjection';
import { CUBE_FACES, type LayeredTarget, withPassState } from '../targets';
import type { StoredImage } from '../../capture/imageStore';

export class ProjectAccumulatePass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;
  private readonly framebuffers: WebGLFramebuffer[] = [];

  constructor(
    private readonly gl: WebGL2RenderingContext,
    readonly accumulation: LayeredTarget,
    readonly falloff: LayeredTarget,
  ) {
    this.program = new Program(gl, fullscreenVert, frag, 'projectAccumulate');
    this.triangle = new FullscreenTriangle(gl);
    for (let face = 0; face < CUBE_FACES; face++) {
      const fb = gl.createFramebuffer()!;
      gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
      gl.framebufferTextureLayer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, accumulation.texture, 0, face);
      gl.framebufferTextureLayer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT1, falloff.texture, 0, face);
      gl.drawBuffers([gl.COLOR_ATTACHMENT0, gl.COLOR_ATTACHMENT1]);
      this.framebuffers.push(fb);
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  clear(): void {
    const gl = this.gl;
    withPassState(gl, () => {
      for (const fb of this.framebuffers) {
        gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
        gl.clearBufferfv(gl.COLOR, 0, [0, 0, 0, 0]);
        gl.clearBufferfv(gl.COLOR, 1, [0, 0, 0, 0]);
      }
    });
  }

  /** Adds one image to every face it reaches. */
  accumulate(image: StoredImage, inverseResponse: WebGLTexture, options: { falloffPixels: number; falloffInWeights: boolean; distrustClipped: boolean }): void {
    const gl = this.gl;
    const p = this.program;
    const size = this.accumulation.size;
    withPassState(gl, () => {
      p.use();
      gl.enable(gl.BLEND);
      gl.blendEquation(gl.FUNC_ADD);
      gl.blendFunc(gl.ONE, gl.ONE);
      gl.viewport(0, 0, size, size);
      bindImageProjection(gl, p, image, inverseResponse, size);
      gl.uniform1f(p.uniform('uFalloffPixels'), options.falloffPixels);
      gl.uniform1i(p.uniform('uFalloffInWeights'), options.falloffInWeights ? 1 : 0);
      gl.uniform1i(p.uniform('uDistrustClipped'), options.distrustClipped ? 1 : 0);
      this.triangle.drawFaces(this.framebuffers, p.uniform('uFace'));
      unbindImageProjection(gl);
    });
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
    for (const fb of this.framebuffers) this.gl.deleteFramebuffer(fb);
  }
}
