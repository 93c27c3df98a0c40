// IBL processing after every probe build (thesis 3.3.5, split-sum after Karis 2013):
// the radiance cube's mip chain, the GGX-prefiltered specular cube (one roughness per
// mip) and the SH9 irradiance coefficients, all on the GPU (no readback, no stall);
// the BRDF lookup once per context.
import { BrdfLutPass, GgxPrefilterPass, ShProjectPass } from '../gpu/passes/iblPasses';
import type { LayeredTarget } from '../gpu/targets';

export interface ProbeLighting {
  /** Prefiltered specular cube: mip l at perceptual roughness l / (levels - 1). */
  specular: WebGLTexture;
  levels: number;
  size: number;
  /** SH9 radiance coefficients, 9 x 6 RGBA32F (per-face rows; see ShProjectPass). */
  sh9: { texture: WebGLTexture; framebuffer: WebGLFramebuffer };
  bytes: number;
}

export const SPECULAR_LEVELS = 6;

export class IblProcessor {
  private readonly prefilter: GgxPrefilterPass;
  private readonly sh: ShProjectPass;
  private readonly lutPass: BrdfLutPass;
  private lutTexture: { texture: WebGLTexture; framebuffer: WebGLFramebuffer; size: number } | null = null;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.prefilter = new GgxPrefilterPass(gl);
    this.sh = new ShProjectPass(gl);
    this.lutPass = new BrdfLutPass(gl);
  }

  /** The split-sum BRDF lookup (128 x 128, 1024 samples), made on first use. */
  get brdfLut(): WebGLTexture {
    this.lutTexture ??= this.lutPass.create(128, 1024);
    return this.lutTexture.texture;
  }

  /** (Re)computes a probe's lighting from its radiance cube (which needs a full mip chain). */
  process(radiance: LayeredTarget, previous: ProbeLighting | null): ProbeLighting {
    const gl = this.gl;
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, radiance.texture);
    gl.generateMipmap(gl.TEXTURE_CUBE_MAP);
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
    const size = radiance.size;
    const levels = Math.min(SPECULAR_LEVELS, Math.log2(size) + 1);
    let lighting = previous;
    if (!lighting || lighting.size !== size) {
      if (lighting) this.release(lighting);
      const specular = gl.createTexture()!;
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, specular);
      gl.texStorage2D(gl.TEXTURE_CUBE_MAP, levels, gl.RGBA16F, size, size);
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
      let bytes = 9 * 6 * 16;
      for (let l = 0; l < levels; l++) bytes += Math.max(1, size >> l) ** 2 * 6 * 8;
      lighting = { specular, levels, size, sh9: this.sh.createTarget(), bytes };
    }
    this.prefilter.run(radiance, lighting.specular, size, levels);
    // SH9 from the 16-texel (or smaller) mip: irradiance is low-frequency.
    const shLevel = Math.max(0, Math.log2(size) - 4);
    this.sh.run(radiance, shLevel, lighting.sh9);
    return lighting;
  }

  readSh9(lighting: ProbeLighting): number[][] {
    return this.sh.readCoefficients(lighting.sh9);
  }

  release(lighting: ProbeLighting): void {
    this.gl.deleteTexture(lighting.specular);
    this.gl.deleteTexture(lighting.sh9.texture);
    this.gl.deleteFramebuffer(lighting.sh9.framebuffer);
  }

  dispose(): void {
    this.prefilter.dispose();
    this.sh.dispose();
    this.lutPass.dispose();
    if (this.lutTexture) {
      this.gl.deleteTexture(this.lutTexture.texture);
      this.gl.deleteFramebuffer(this.lutTexture.framebuffer);
    }
  }
}
