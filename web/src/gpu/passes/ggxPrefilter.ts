// GPU pass: the GGX-prefiltered specular cube (split-sum, Karis 2013;
// shaders/passes/ggxPrefilter.frag): radiance cube (with mips) -> one GGX roughness per
// mip of the output, one face of one level at a time (the unit a rebuild spreads over
// frames).
import frag from '../../../../shaders/passes/ggxPrefilter.frag?raw';
import { levelRoughness } from '../../common/specularLod';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { CUBE_FACES, type LayeredTarget } from '../targets';
import { ggxSampleTable } from './ggxSamples';


/**
 * GGX samples per texel for a level of perceptual roughness r. The cost of a level is
 * its texels times its samples, and the sharp levels are the big ones (mip 0, r = 0.087,
 * is the cube's full size); with filtered importance sampling a narrow lobe reads a
 * sharp, low-variance mip and needs few samples. Measured with `npm run bench -- --only
 * prefilter` (three scenes, 128 and 256 px, SwiftShader): 64 / 128 samples for the levels
 * below r = 0.15 / 0.3 took 350 ms for error means 0.65-0.79x PMREM's; 48 / 96 took
 * 320-365 ms for 0.38-0.76x (32 / 64: 200 ms, but 1.02x on kiara). Since the compact
 * sources left the residual (no sun in the sampled cube), 24 samples at level 0 and 48 at
 * level 1 (r = 0.184) keep every row's error (kiara, rooitou, studio: r <= 0.2 within
 * 0.4 points of 48 / 96) and take 3.4-4.9x less time than PMREM at 256 px, against
 * 2.4-3.0x; 48 at level 2 (r = 0.29) raised the error at r = 0.3 from 7.7% to 13% on
 * studio_small_03, so it keeps 96.
 */
export function prefilterSampleCount(r: number): number {
  return r < 0.15 ? 24 : r < 0.25 ? 48 : r < 0.3 ? 96 : r < 0.5 ? 256 : 512;
}

/**
 * Rough levels integrate over a small source mip instead of sampling (0: sample). With
 * wide lobes a few hundred samples miss or hit a tiny bright source at random: on
 * studio_small_03 (softboxes) and rooitou_park (sun), 128 px cubes, sampling erred by
 * 5-41% at roughness 0.6-1 against the brute-force convolution (the bench's comparison).
 * Integrating over the 16-texel mip (1536 texels, exact at that resolution: the mip chain
 * keeps the energy) fixes that; the 8-texel mip was too coarse for a sun (15-19%).
 * From r = 0.4 (the 16-px level, r = 0.42) rather than 0.5, the softboxes' error mean fell
 * from 0.79x to 0.73x PMREM's for 15% more time.
 */
export function prefilterIntegrationSize(r: number, sourceSize: number): number {
  return r >= 0.4 && sourceSize >= 16 ? 16 : 0;
}

export class GgxPrefilterPass extends FullscreenPass {
  private readonly framebuffer: WebGLFramebuffer;
  /** Sample tables by (alpha, count, source size, LOD bias): made once, reused by every build. */
  private readonly sampleTables = new Map<string, { texture: WebGLTexture; count: number }>();

  constructor(gpu: GpuContext) {
    super(gpu, 'ggxPrefilter', frag, { blend: null, textureUnits: [0, 1] });
    this.framebuffer = this.gl.createFramebuffer()!;
  }

  /**
   * source: radiance cube whose mip chain is complete (generateMipmap'd); output: cube
   * with `levels` mips, level l prefiltered at roughness levelRoughness(l, levels).
   * sampleCount: per level by default (prefilterSampleCount); a number forces one count.
   */
  run(source: LayeredTarget, output: WebGLTexture, outputSize: number, levels: number, sampleCount?: number, lodBias = 0.5): void {
    for (let level = 0; level < levels; level++) this.runLevel(source, output, outputSize, levels, level, sampleCount, lodBias);
  }

  /** Every face of one level. */
  runLevel(source: LayeredTarget, output: WebGLTexture, outputSize: number, levels: number, level: number, sampleCount?: number, lodBias = 0.5): void {
    for (let face = 0; face < CUBE_FACES; face++) this.runFace(source, output, outputSize, levels, level, face, sampleCount, lodBias);
  }

  /** One face of one level: the unit of work a rebuild spreads over frames. */
  runFace(source: LayeredTarget, output: WebGLTexture, outputSize: number, levels: number, level: number, face: number, sampleCount?: number, lodBias = 0.5): void {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, source.texture, 'uSource');
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
      const size = Math.max(1, outputSize >> level);
      const r = levelRoughness(level, levels);
      const alpha = r * r;
      const integrate = sampleCount !== undefined ? 0 : prefilterIntegrationSize(r, source.size);
      const table = this.sampleTable(alpha, integrate > 0 ? 1 : sampleCount ?? prefilterSampleCount(r), source.size, lodBias);
      this.bindTexture(1, gl.TEXTURE_2D, table.texture, 'uSamples');
      gl.uniform1i(p.uniform('uSampleCount'), table.count);
      gl.uniform1i(p.uniform('uIntegrateSize'), integrate);
      gl.uniform1f(p.uniform('uIntegrateLod'), integrate > 0 ? Math.log2(source.size / integrate) : 0);
      gl.uniform1f(p.uniform('uAlpha'), alpha);
      gl.uniform1f(p.uniform('uFaceSize'), size);
      gl.viewport(0, 0, size, size);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, output, level);
      gl.uniform1i(p.uniform('uFace'), face);
      this.gpu.drawTriangle();
    });
  }

  private sampleTable(alpha: number, count: number, sourceSize: number, lodBias: number): { texture: WebGLTexture; count: number } {
    const key = `${alpha}:${count}:${sourceSize}:${lodBias}`;
    let t = this.sampleTables.get(key);
    if (!t) {
      const gl = this.gl;
      const data = ggxSampleTable(alpha, count, sourceSize, lodBias);
      const texture = gl.createTexture()!;
      const previous = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
      gl.bindTexture(gl.TEXTURE_2D, texture);
      gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, data.length / 4, 1);
      gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, data.length / 4, 1, gl.RGBA, gl.FLOAT, data);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      gl.bindTexture(gl.TEXTURE_2D, previous);
      t = { texture, count: data.length / 4 };
      this.sampleTables.set(key, t);
    }
    return t;
  }

  override dispose(): void {
    this.gl.deleteFramebuffer(this.framebuffer);
    for (const t of this.sampleTables.values()) this.gl.deleteTexture(t.texture);
    this.sampleTables.clear();
  }
}
