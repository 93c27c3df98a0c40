// GPU pass: the ambient estimate of a build (shaders/passes/ambientSums.frag): per
// face, the solid-angle- and coverage-weighted sum of captured radiance and the sum of
// weights, into texel (face, 0) of a 6 x 1 RGBA32F target. The ambient colour is
// their ratio over all faces, computed by the extraction on the GPU (no readback).
// mode 'hdr' reads the accumulation and falloff targets; 'sdr' the SDR target.
import frag from '../../../../shaders/passes/ambientSums.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { Program } from '../program';
import type { ReadRect } from '../fencedRead';
import { CUBE_FACES, type LayeredTarget, createFloatTarget2D } from '../targets';

/** Accumulated weight (sum of w t^2) below which a texel counts as empty. */
export const MIN_ACCUMULATED_WEIGHT = 1e-30;

export type ExtractionMode = 'hdr' | 'sdr';

export interface ExtractionInputs {
  mode: ExtractionMode;
  /** HDR: the accumulation (RGB = sum w t f^-1(y), A = mean w t^2); SDR: the SDR target. */
  accumulation: LayeredTarget;
  /** HDR: falloff sum (R) and per-channel weight sums (GBA); SDR: unused. */
  falloff: LayeredTarget | null;
  /** Divide each channel by its own weight sum (ours) or by the channel mean (thesis). */
  perChannel: boolean;
  /** Coverage = clamp(gain x summed falloff, 0, 1). */
  coverageGain: number;
}

/** Binds what both the ambient and the extraction shaders read (units 0 and 1). */
export function bindExtractionInputs(gl: WebGL2RenderingContext, p: Program, x: ExtractionInputs): void {
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D_ARRAY, x.accumulation.texture);
  gl.uniform1i(p.uniform('uAccumulation'), 0);
  gl.activeTexture(gl.TEXTURE1);
  gl.bindTexture(gl.TEXTURE_2D_ARRAY, (x.falloff ?? x.accumulation).texture);
  gl.uniform1i(p.uniform('uFalloff'), 1);
  gl.uniform1i(p.uniform('uMode'), x.mode === 'hdr' ? 0 : 1);
  gl.uniform1f(p.uniform('uMinWeight'), MIN_ACCUMULATED_WEIGHT);
  gl.uniform1i(p.uniform('uPerChannel'), x.perChannel ? 1 : 0);
  gl.uniform1f(p.uniform('uCoverageGain'), x.coverageGain);
}

export class AmbientSumsPass extends FullscreenPass {
  /** 6 x 1 RGBA32F: (sum radiance * w, sum w) per face. */
  readonly sums: WebGLTexture;
  private readonly framebuffer: WebGLFramebuffer;

  constructor(gpu: GpuContext) {
    super(gpu, 'ambientSums', frag, { blend: null, textureUnits: [0, 1] });
    const target = createFloatTarget2D(this.gl, CUBE_FACES, 1);
    this.sums = target.texture;
    this.framebuffer = target.framebuffer;
  }

  run(inputs: ExtractionInputs): void {
    this.withState((p) => {
      bindExtractionInputs(this.gl, p, inputs);
      this.gl.uniform1i(p.uniform('uFaceSize'), inputs.accumulation.size);
      this.drawInto(this.framebuffer, [0, 0, CUBE_FACES, 1]);
    });
  }

  /** The sums' texels as a read-back rectangle (the build's fenced read, fencedRead.ts). */
  get sumsRect(): ReadRect {
    return { framebuffer: this.framebuffer, width: CUBE_FACES, height: 1 };
  }

  /** The last ambient estimate, read now (6 texels; it stalls: tests and the lab). */
  readAmbient(): [number, number, number] {
    const gl = this.gl;
    const px = new Float32Array(CUBE_FACES * 4);
    const previous = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.framebuffer);
    gl.readPixels(0, 0, CUBE_FACES, 1, gl.RGBA, gl.FLOAT, px);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previous);
    return ambientFromSums(px);
  }

  override dispose(): void {
    this.gl.deleteTexture(this.sums);
    this.gl.deleteFramebuffer(this.framebuffer);
  }
}

/** The ambient colour from the six faces' (sum radiance * w, sum w) texels: their ratio over all faces. */
export function ambientFromSums(px: Float32Array): [number, number, number] {
  let r = 0, g = 0, b = 0, w = 0;
  for (let f = 0; f < CUBE_FACES; f++) (r += px[f * 4]!), (g += px[f * 4 + 1]!), (b += px[f * 4 + 2]!), (w += px[f * 4 + 3]!);
  return w > 0 ? [r / w, g / w, b / w] : [0, 0, 0];
}
