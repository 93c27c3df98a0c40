// GPU passes of the IBL processing (split-sum, Karis 2013), after every probe build:
//   GgxPrefilterPass  radiance cube (with mips) -> specular cube, one GGX roughness per mip
// (SH9 irradiance is computed on the CPU for now, web/src/ibl/sh9.ts: a GPU projection
// gave wrong band-1/2 sums on SwiftShader and is left for the IBL issue.)
//   BrdfLutPass       the split-sum scale/bias table, once
import brdfFrag from '../../../../shaders/passes/brdfLut.frag?raw';
import fullscreenVert from '../../../../shaders/passes/fullscreen.vert?raw';
import prefilterFrag from '../../../../shaders/passes/ggxPrefilter.frag?raw';
import { FullscreenTriangle } from '../fullscreen';
import { Program } from '../program';
import { CUBE_FACES, type LayeredTarget, withPassState } from '../targets';

/** Perceptual roughness of specular mip level l of `levels`: linear from 0 (mirror) to 1. */
export function levelRoughness(level: number, levels: number): number {
  return levels > 1 ? level / (levels - 1) : 0;
}

export class GgxPrefilterPass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;
  private readonly framebuffer: WebGLFramebuffer;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, fullscreenVert, prefilterFrag, 'ggxPrefilter');
    this.triangle = new FullscreenTriangle(gl);
    this.framebuffer = gl.createFramebuffer()!;
  }

  /**
   * source: radiance cube whose mip chain is complete (generateMipmap'd); output: cube
   * with `levels` mips, level l prefiltered at roughness levelRoughness(l, levels).
   */
  // Defaults as tested (e2e/ibl.spec.ts): 512 samples, LOD bias 0.5, 0.4-1.4% from brute force.
  run(source: LayeredTarget, output: WebGLTexture, outputSize: number, levels: number, sampleCount = 512, lodBias = 0.5): void {
    const gl = this.gl;
    const p = this.program;
    withPassState(gl, () => {
      gl.disable(gl.BLEND);
      p.use();
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, source.texture);
      gl.uniform1i(p.uniform('uSource'), 0);
      gl.uniform1f(p.uniform('uSourceSize'), source.size);
      gl.uniform1f(p.uniform('uLodBias'), lodBias);
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
      for (let level = 0; level < levels; level++) {
        const size = Math.max(1, outputSize >> level);
        const r = levelRoughness(level, levels);
        // Level 0 is the radiance itself: a near-zero lobe reads exactly the texel.
        gl.uniform1f(p.uniform('uAlpha'), Math.max(r * r, 1e-4));
        gl.uniform1i(p.uniform('uSampleCount'), level === 0 ? 1 : sampleCount);
        gl.uniform1f(p.uniform('uFaceSize'), size);
        gl.viewport(0, 0, size, size);
        for (let face = 0; face < CUBE_FACES; face++) {
          gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, output, level);
          gl.uniform1i(p.uniform('uFace'), face);
          this.triangle.draw();
        }
      }
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
    });
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
    this.gl.deleteFramebuffer(this.framebuffer);
  }
}

export class BrdfLutPass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, fullscreenVert, brdfFrag, 'brdfLut');
    this.triangle = new FullscreenTriangle(gl);
  }

  /** An RGBA32F size x size table: (scale, bias) at (NoV = x, roughness = y), texel centres. */
  create(size = 128, sampleCount = 1024): { texture: WebGLTexture; framebuffer: WebGLFramebuffer; size: number } {
    const gl = this.gl;
    const texture = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, size, size);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    gl.bindTexture(gl.TEXTURE_2D, null);
    const framebuffer = gl.createFramebuffer()!;
    const p = this.program;
    withPassState(gl, () => {
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
      gl.disable(gl.BLEND);
      p.use();
      gl.uniform2f(p.uniform('uSize'), size, size);
      gl.uniform1i(p.uniform('uSampleCount'), sampleCount);
      gl.viewport(0, 0, size, size);
      this.triangle.draw();
    });
    return { texture, framebuffer, size };
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
  }
}
