// GPU passes of the IBL processing (split-sum, Karis 2013), after every probe build:
//   GgxPrefilterPass  radiance cube (with mips) -> specular cube, one GGX roughness per mip
//   ShProjectPass     radiance cube -> SH9 coefficients (9 x 6 RGBA32F: per face, with the
//                     face's solid-angle sum in alpha), stays on the GPU
//   BrdfLutPass       the split-sum scale/bias table, once
import brdfFrag from '../../../../shaders/passes/brdfLut.frag?raw';
import fullscreenVert from '../../../../shaders/passes/fullscreen.vert?raw';
import prefilterFrag from '../../../../shaders/passes/ggxPrefilter.frag?raw';
import shFrag from '../../../../shaders/passes/shProject.frag?raw';
import irradianceFrag from '../../../../shaders/passes/irradianceConvolve.frag?raw';
import { ggxSampleTable } from '../../ibl/ggxSamples';
import { FullscreenTriangle } from '../fullscreen';
import { Program } from '../program';
import { CUBE_FACES, type LayeredTarget, createFloatTarget2D, withPassState } from '../targets';

/** Perceptual roughness of specular mip level l of `levels`: linear from 0 (mirror) to 1. */
export function levelRoughness(level: number, levels: number): number {
  return levels > 1 ? level / (levels - 1) : 0;
}

/**
 * GGX samples per texel for a level of perceptual roughness r. The cost of a level is
 * its texels times its samples, and the sharp levels are the big ones; with filtered
 * importance sampling a narrow lobe reads a sharp, low-variance mip and needs few samples,
 * while the wide lobes hit the LOD cap (16-texel level) and need more. Measured against
 * brute force (npm run bench, kiara, 128 px cube, SwiftShader): 512 everywhere gave
 * 0.8-2.2% per roughness in 519 ms; this schedule 1.0-2.2% in 181 ms.
 */
export function prefilterSampleCount(r: number): number {
  return r < 0.3 ? 128 : r < 0.5 ? 256 : 512;
}

/**
 * Rough levels integrate over a small source mip instead of sampling (0: sample). With
 * wide lobes a few hundred samples miss or hit a tiny bright source at random: on
 * studio_small_03 (softboxes) and rooitou_park (sun), 128 px cubes, sampling erred by
 * 5-41% at roughness 0.6-1 against the brute-force convolution (the bench's comparison).
 * Integrating over the 16-texel mip (1536 texels) gives 0.6-6.8% there (0.1-1.7% on
 * lebombo) for 20% more time; the 8-texel mip was too coarse for a sun (15-19%), and
 * integrating r = 0.4 too helped the softboxes but not the sun, at twice the cost.
 */
export function prefilterIntegrationSize(r: number, sourceSize: number): number {
  return r >= 0.5 && sourceSize >= 16 ? 16 : 0;
}

export class GgxPrefilterPass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;
  private readonly framebuffer: WebGLFramebuffer;
  /** Sample tables by (alpha, count, source size, LOD bias): made once, reused by every build. */
  private readonly sampleTables = new Map<string, { texture: WebGLTexture; count: number }>();

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, fullscreenVert, prefilterFrag, 'ggxPrefilter');
    this.triangle = new FullscreenTriangle(gl);
    this.framebuffer = gl.createFramebuffer()!;
  }

  /**
   * source: radiance cube whose mip chain is complete (generateMipmap'd); output: cube
   * with `levels` mips, level l prefiltered at roughness levelRoughness(l, levels).
   * sampleCount: per level by default (prefilterSampleCount); a number forces one count.
   */
  run(source: LayeredTarget, output: WebGLTexture, outputSize: number, levels: number, sampleCount?: number, lodBias = 0.5): void {
    for (let level = 0; level < levels; level++) for (let face = 0; face < CUBE_FACES; face++) this.runFace(source, output, outputSize, levels, level, face, sampleCount, lodBias);
  }

  /** One face of one level: the unit of work a rebuild spreads over frames. */
  runFace(source: LayeredTarget, output: WebGLTexture, outputSize: number, levels: number, level: number, face: number, sampleCount?: number, lodBias = 0.5): void {
    const gl = this.gl;
    const p = this.program;
    withPassState(gl, () => {
      gl.disable(gl.BLEND);
      p.use();
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, source.texture);
      gl.uniform1i(p.uniform('uSource'), 0);
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
      const size = Math.max(1, outputSize >> level);
      const r = levelRoughness(level, levels);
      // Level 0 is the radiance itself: a near-zero lobe reads exactly the texel.
      const alpha = Math.max(r * r, 1e-4);
      const integrate = level === 0 || sampleCount !== undefined ? 0 : prefilterIntegrationSize(r, source.size);
      const table = this.sampleTable(alpha, level === 0 || integrate > 0 ? 1 : sampleCount ?? prefilterSampleCount(r), source.size, lodBias);
      gl.activeTexture(gl.TEXTURE1);
      gl.bindTexture(gl.TEXTURE_2D, table.texture);
      gl.uniform1i(p.uniform('uSamples'), 1);
      gl.uniform1i(p.uniform('uSampleCount'), table.count);
      gl.uniform1i(p.uniform('uIntegrateSize'), integrate);
      gl.uniform1f(p.uniform('uIntegrateLod'), integrate > 0 ? Math.log2(source.size / integrate) : 0);
      gl.uniform1f(p.uniform('uAlpha'), alpha);
      gl.uniform1f(p.uniform('uFaceSize'), size);
      gl.viewport(0, 0, size, size);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, output, level);
      gl.uniform1i(p.uniform('uFace'), face);
      this.triangle.draw();
      gl.bindTexture(gl.TEXTURE_2D, null);
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
    });
  }

  private sampleTable(alpha: number, count: number, sourceSize: number, lodBias: number): { texture: WebGLTexture; count: number } {
    const key = `${alpha}:${count}:${sourceSize}:${lodBias}`;
    let t = this.sampleTables.get(key);
    if (!t) {
      const gl = this.gl;
      const data = ggxSampleTable(alpha, count, sourceSize, lodBias);
      const texture = gl.createTexture()!;
      gl.bindTexture(gl.TEXTURE_2D, texture);
      gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, data.length / 4, 1);
      gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, data.length / 4, 1, gl.RGBA, gl.FLOAT, data);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      t = { texture, count: data.length / 4 };
      this.sampleTables.set(key, t);
    }
    return t;
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
    this.gl.deleteFramebuffer(this.framebuffer);
    for (const t of this.sampleTables.values()) this.gl.deleteTexture(t.texture);
    this.sampleTables.clear();
  }
}

/** Diffuse irradiance / pi as a small cube map (shaders/passes/irradianceConvolve.frag). */
export class IrradianceCubePass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, fullscreenVert, irradianceFrag, 'irradianceConvolve');
    this.triangle = new FullscreenTriangle(gl);
  }

  /** source: radiance cube with its mip chain; output: a size x size cube target. */
  run(source: LayeredTarget, output: LayeredTarget, sampleCount = 1024): void {
    const gl = this.gl;
    const p = this.program;
    withPassState(gl, () => {
      gl.disable(gl.BLEND);
      p.use();
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, source.texture);
      gl.uniform1i(p.uniform('uSource'), 0);
      gl.uniform1f(p.uniform('uSourceSize'), source.size);
      gl.uniform1f(p.uniform('uFaceSize'), output.size);
      gl.uniform1i(p.uniform('uSampleCount'), sampleCount);
      gl.viewport(0, 0, output.size, output.size);
      this.triangle.drawFaces(output.framebuffers, p.uniform('uFace'));
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
    });
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
  }
}

export class ShProjectPass {
  private readonly program: Program;
  private readonly triangle: FullscreenTriangle;

  constructor(private readonly gl: WebGL2RenderingContext) {
    this.program = new Program(gl, fullscreenVert, shFrag, 'shProject');
    this.triangle = new FullscreenTriangle(gl);
  }

  /** The 9 x 6 RGBA32F target (coefficient k, face f at texel (k, f)) and its framebuffer. */
  createTarget(): { texture: WebGLTexture; framebuffer: WebGLFramebuffer } {
    return createFloatTarget2D(this.gl, 9, 6);
  }

  /** Projects mip `level` of the source (face size source.size >> level). */
  run(source: LayeredTarget, level: number, target: { framebuffer: WebGLFramebuffer }): void {
    const gl = this.gl;
    const p = this.program;
    withPassState(gl, () => {
      gl.disable(gl.BLEND);
      p.use();
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, source.texture);
      gl.uniform1i(p.uniform('uSource'), 0);
      gl.uniform1i(p.uniform('uLevel'), level);
      gl.uniform1i(p.uniform('uFaceSize'), Math.max(1, source.size >> level));
      gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffer);
      gl.viewport(0, 0, 9, 6);
      this.triangle.draw();
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
    });
  }

  /** The nine RGB coefficients (reads back 54 texels: tests and UI, not per frame). */
  readCoefficients(target: { framebuffer: WebGLFramebuffer }): number[][] {
    const gl = this.gl;
    const px = new Float32Array(9 * 6 * 4);
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffer);
    gl.readPixels(0, 0, 9, 6, gl.RGBA, gl.FLOAT, px);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    return combineShRows(px);
  }

  dispose(): void {
    this.program.dispose();
    this.triangle.dispose();
  }
}

/** Adds the six per-face rows and rescales so the solid angles total 4 pi. */
export function combineShRows(px: Float32Array): number[][] {
  let omega = 0;
  for (let f = 0; f < 6; f++) omega += px[(f * 9) * 4 + 3]!;
  const scale = (4 * Math.PI) / omega;
  const out = Array.from({ length: 9 }, () => [0, 0, 0]);
  for (let f = 0; f < 6; f++) for (let k = 0; k < 9; k++) for (let c = 0; c < 3; c++) out[k]![c] = out[k]![c]! + px[(f * 9 + k) * 4 + c]! * scale;
  return out;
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
    const { texture, framebuffer } = createFloatTarget2D(gl, size, size, gl.LINEAR);
    const p = this.program;
    withPassState(gl, () => {
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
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
