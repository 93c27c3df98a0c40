// IBL processing after every probe build (thesis 3.3.5, split-sum after Karis 2013):
// the radiance cube's mip chain, its compact bright sources taken out as lights
// (common/compactSources.ts), the GGX-prefiltered specular cube of the rest (one roughness
// per mip), the irradiance cube of the rest and the SH9 diffuse light of the whole, all
// on the GPU (no readback, no stall); the BRDF lookup once per context.
import type { GpuContext } from '../gpu/gpuContext';
import { type BrdfLut, BrdfLutPass } from '../gpu/passes/brdfLut';
import { GgxPrefilterPass } from '../gpu/passes/ggxPrefilter';
import { IrradianceConvolvePass } from '../gpu/passes/irradianceConvolve';
import { ShProjectPass, type ShTarget } from '../gpu/passes/shProject';
import { CubeDownsamplePass, type DownsampleKernel } from '../gpu/passes/cubeDownsample';
import { CompactSourceResidualPass } from '../gpu/passes/compactSourceResidual';
import { COMPACT_SOURCES_BYTES, type CompactSources, CompactSourceSelectPass, clearCompactSources, createCompactSources, disposeCompactSources } from '../gpu/passes/compactSourceSelect';
import { CompactSourceTilesPass } from '../gpu/passes/compactSourceTiles';
import { SpecularBakePass } from '../gpu/passes/specularBake';
import { levelRoughness } from '../common/specularLod';
import { type LayeredTarget, createCubeTarget, disposeTarget, generateCubeMips, readFaces } from '../gpu/targets';

export interface ProbeLighting {
  /**
   * The mirror (roughness 0) of the specular read: the residual radiance (`residual`) when
   * sources are taken out, else the radiance cube the lighting was made from, which is not
   * owned here (whoever made the lighting keeps it alive as long as the lighting).
   */
  mirror: WebGLTexture;
  /** The radiance less its compact sources, with its mip chain (owned); null with sources off. */
  residual: LayeredTarget | null;
  /** The compact sources as lights (shaders/chunks/compactSources.glsl; none with sources off). */
  sources: CompactSources;
  /** Prefiltered specular cube of the residual: mip l at perceptual roughness levelRoughness(l, levels) (common/specularLod.ts; the last below 1). */
  specular: WebGLTexture;
  levels: number;
  size: number;
  /** SH9 radiance coefficients, 9 x 6 RGBA32F (per-face rows; see ShProjectPass). */
  sh9: ShTarget;
  /**
   * Irradiance / pi of the residual (of the radiance with sources off) as a 16-texel cube
   * (not band-limited): the default diffuse source and the specular read's r = 1 node.
   * Readers add the sources' cosine lobes (compactSourcesIrradianceOverPi).
   */
  irradiance: LayeredTarget;
  bytes: number;
  /** Counts the (re)computations of this lighting (start()): whoever caches from it (the ground shadow) compares. */
  generation: number;
}

export const IRRADIANCE_SIZE = 16;

/**
 * The mip the irradiance pass sums over, texels a face: the radiance's 32-px mip (its
 * 16-px mip erred 3% on rooitou_park's sun), or with the sources taken out as lights the
 * residual's IRRADIANCE_RESIDUAL_SIZE-px mip (shading adds the lights' cosine lobes in closed form).
 */
export const IRRADIANCE_RADIANCE_SIZE = 32;
export const IRRADIANCE_RESIDUAL_SIZE = 16;

export const SPECULAR_LEVELS = 6;

/**
 * The specular cube's face size for a radiance cube of `radianceSize`: the same up to 128,
 * 128 beyond. Its mip 0 holds the first blurred lobe (r = 0.087, about 1.2 texels wide at
 * 128 px); the mirror reads the radiance at its own size. At 256 px a 256-px specular cube
 * cost 1.4 s on SwiftShader (1.1x PMREM's time) for no gain in accuracy (npm run bench).
 */
export function specularCubeSize(radianceSize: number): number {
  return Math.min(radianceSize, 128);
}

/** The prefiltered specular cube: RGBA16F, `levels` mips, trilinear (shading reads between levels). */
export function createSpecularCube(gl: WebGL2RenderingContext, size: number, levels: number): WebGLTexture {
  const specular = gl.createTexture()!;
  const previous = gl.getParameter(gl.TEXTURE_BINDING_CUBE_MAP) as WebGLTexture | null;
  gl.bindTexture(gl.TEXTURE_CUBE_MAP, specular);
  gl.texStorage2D(gl.TEXTURE_CUBE_MAP, levels, gl.RGBA16F, size, size);
  gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
  gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  gl.bindTexture(gl.TEXTURE_CUBE_MAP, previous);
  return specular;
}

export interface IblJob {
  /** What the prefilter reads: the residual, or the radiance with sources off. */
  radiance: LayeredTarget;
  lighting: ProbeLighting;
  /** Next unit: level * 6 + face. */
  next: number;
}

/**
 * How the radiance cube's mip chain is made: 'generate-mipmap' (the driver's equal-weight
 * box, the thesis's and the first versions'), or by solid angle (CubeDownsamplePass).
 */
export type MipChain = 'generate-mipmap' | DownsampleKernel;

export const DEFAULT_MIP_CHAIN: MipChain = 'box';

/**
 * 'lights': compact bright sources become lights and the prefilter sees the rest (the
 * default); 'off': everything is prefiltered (the thesis's and the first versions').
 */
export type CompactSourceMode = 'lights' | 'off';

/** One per GPU context: every probe, the static room, the platform estimate and the ground truth share it. */
export class IblProcessor {
  private readonly gl: WebGL2RenderingContext;
  private readonly tiles: CompactSourceTilesPass;
  private readonly select: CompactSourceSelectPass;
  private readonly residualPass: CompactSourceResidualPass;
  private readonly bake: SpecularBakePass;
  private readonly prefilter: GgxPrefilterPass;
  private readonly sh: ShProjectPass;
  private readonly lutPass: BrdfLutPass;
  private readonly irradiancePass: IrradianceConvolvePass;
  private readonly downsample: CubeDownsamplePass;
  private lutTexture: BrdfLut | null = null;

  constructor(
    gpu: GpuContext,
    readonly mipChain: MipChain = DEFAULT_MIP_CHAIN,
    readonly compactSources: CompactSourceMode = 'lights',
  ) {
    this.gl = gpu.gl;
    this.tiles = new CompactSourceTilesPass(gpu);
    this.select = new CompactSourceSelectPass(gpu);
    this.residualPass = new CompactSourceResidualPass(gpu);
    this.bake = new SpecularBakePass(gpu);
    this.downsample = new CubeDownsamplePass(gpu);
    this.prefilter = new GgxPrefilterPass(gpu);
    this.sh = new ShProjectPass(gpu);
    this.lutPass = new BrdfLutPass(gpu);
    this.irradiancePass = new IrradianceConvolvePass(gpu);
  }

  /** The split-sum BRDF lookup (128 x 128, 1024 samples), made on first use. */
  get brdfLut(): WebGLTexture {
    this.lutTexture ??= this.lutPass.create(128, 1024);
    return this.lutTexture.texture;
  }

  /** (Re)computes a probe's lighting from its radiance cube, all at once (tests, eval). */
  process(radiance: LayeredTarget, previous: ProbeLighting | null): ProbeLighting {
    const job = this.start(radiance, previous);
    while (!this.step(job)) {
      /* all steps now */
    }
    return job.lighting;
  }

  /**
   * Starts a (re)computation to run in steps (step() per frame), so a rebuild never
   * stalls rendering: the mips and SH9 first, then one face of one prefilter level per
   * step. The specular cube is updated in place, so for those few frames the object
   * sees a mix of the old and new prefiltered levels; SH9 is new at once.
   */
  start(radiance: LayeredTarget, previous: ProbeLighting | null): IblJob {
    const gl = this.gl;
    this.makeMips(radiance);
    const size = specularCubeSize(radiance.size);
    const levels = Math.min(SPECULAR_LEVELS, Math.log2(size) + 1);
    const withSources = this.compactSources === 'lights';
    let lighting = previous;
    if (!lighting || lighting.size !== size || (lighting.residual?.size ?? radiance.size) !== radiance.size || (lighting.residual !== null) !== withSources) {
      if (lighting) this.release(lighting);
      const specular = createSpecularCube(gl, size, levels);
      let bytes = 9 * 6 * 16 + IRRADIANCE_SIZE * IRRADIANCE_SIZE * 6 * 8 + COMPACT_SOURCES_BYTES;
      for (let l = 0; l < levels; l++) bytes += Math.max(1, size >> l) ** 2 * 6 * 8;
      const irradiance = createCubeTarget(gl, IRRADIANCE_SIZE, gl.RGBA16F, 'irradiance');
      const residual = withSources ? createCubeTarget(gl, radiance.size, gl.RGBA16F, 'residual radiance', Math.log2(radiance.size) + 1) : null;
      if (residual) bytes += residual.bytes;
      lighting = { mirror: radiance.texture, residual, sources: createCompactSources(gl), specular, levels, size, sh9: this.sh.createTarget(), irradiance, bytes, generation: 0 };
    }
    lighting.generation++;
    const prefilterSource = this.takeSources(radiance, lighting);
    // SH9 from the 64-texel (or smaller) mip: a sun moved to the centre of a 16-px texel
    // (up to 2.8 degrees) shifted rooitou_park's band-2 coefficients by 7% of the DC term,
    // 1.6% at 32 px (e2e/ibl.spec.ts); 54 outputs, so the larger mip costs little.
    this.sh.run(radiance, Math.max(0, Math.log2(size) - 6), lighting.sh9);
    this.makeIrradiance(prefilterSource, lighting);
    return { radiance: prefilterSource, lighting, next: 0 };
  }

  /**
   * The compact sources of `radiance` (its mips made) into the lighting's lights and the
   * rest into its residual with the residual's mip chain (no readback: the lights stay on
   * the GPU); returns what the prefilter reads (the residual, or the radiance itself with
   * sources off).
   */
  private takeSources(radiance: LayeredTarget, lighting: ProbeLighting, stageDone?: (stage: string) => void): LayeredTarget {
    let source = radiance;
    if (lighting.residual) {
      const tiles = this.tiles.run(radiance);
      stageDone?.('tiles');
      this.select.run(tiles, radiance.size, lighting.sources);
      stageDone?.('select');
      this.residualPass.run(radiance, lighting.sources, lighting.residual);
      stageDone?.('residual');
      this.makeMips(lighting.residual);
      stageDone?.('residual mips');
      source = lighting.residual;
    } else {
      clearCompactSources(this.gl, lighting.sources);
    }
    lighting.mirror = source.texture;
    return source;
  }

  /** The irradiance / pi cube of `source` (takeSources' result: the residual, or the radiance with sources off). */
  private makeIrradiance(source: LayeredTarget, lighting: ProbeLighting): void {
    const integrate = lighting.residual ? IRRADIANCE_RESIDUAL_SIZE : IRRADIANCE_RADIANCE_SIZE;
    this.irradiancePass.run(source, lighting.irradiance, integrate);
  }

  /**
   * The specular part alone, all at once, into a lighting start() made for this radiance
   * (the bench's prefilter timing): mips, sources, every prefilter level and the
   * irradiance cube (the specular read's r = 1 node). `stageDone` (the bench's breakdown)
   * is called after each stage: mips, then with sources on tiles, select, residual and
   * residual mips, then level 0, 1, .., then irradiance.
   */
  specularOnly(radiance: LayeredTarget, lighting: ProbeLighting, stageDone?: (stage: string) => void): void {
    this.makeMips(radiance);
    stageDone?.('mips');
    const source = this.takeSources(radiance, lighting, stageDone);
    for (let level = 0; level < lighting.levels; level++) {
      this.prefilter.runLevel(source, lighting.specular, lighting.size, lighting.levels, level);
      stageDone?.(`level ${level}`);
    }
    this.makeIrradiance(source, lighting);
    stageDone?.('irradiance');
  }

  /** The radiance cube's mip chain (every level; the cube has log2(size) + 1). */
  makeMips(radiance: LayeredTarget): void {
    if (this.mipChain === 'generate-mipmap') generateCubeMips(this.gl, radiance.texture);
    else this.downsample.run(radiance.texture, radiance.size, Math.log2(radiance.size) + 1, this.mipChain);
  }

  /** Runs one unit of the job; true when the job is complete. */
  step(job: IblJob): boolean {
    const { levels, size } = job.lighting;
    const total = levels * 6;
    if (job.next >= total) return true;
    const level = Math.floor(job.next / 6);
    this.prefilter.runFace(job.radiance, job.lighting.specular, size, levels, level, job.next % 6);
    job.next++;
    return job.next >= total;
  }

  /**
   * The specular cube's levels as float faces with the compact sources added back at each
   * level's roughness (the exports: a prefiltered cube for renderers without the lights).
   * Reads back, so it stalls: on request only, never per frame.
   */
  readSpecularLevels(lighting: ProbeLighting): Array<{ size: number; faces: Float32Array[] }> {
    const gl = this.gl;
    return Array.from({ length: lighting.levels }, (_, level) => {
      const size = Math.max(1, lighting.size >> level);
      const out = createCubeTarget(gl, size, gl.RGBA16F, 'baked specular level'); // the specular cube's own format
      this.bake.run(lighting.specular, level, levelRoughness(level, lighting.levels), lighting.sources, out);
      const faces = readFaces(gl, out);
      disposeTarget(gl, out);
      return { size, faces };
    });
  }

  readSh9(lighting: ProbeLighting): number[][] {
    return this.sh.readCoefficients(lighting.sh9);
  }

  release(lighting: ProbeLighting): void {
    this.gl.deleteTexture(lighting.specular);
    this.gl.deleteTexture(lighting.sh9.texture);
    this.gl.deleteFramebuffer(lighting.sh9.framebuffer);
    disposeTarget(this.gl, lighting.irradiance);
    if (lighting.residual) disposeTarget(this.gl, lighting.residual);
    disposeCompactSources(this.gl, lighting.sources);
  }

  dispose(): void {
    this.tiles.dispose();
    this.select.dispose();
    this.residualPass.dispose();
    this.bake.dispose();
    this.prefilter.dispose();
    this.sh.dispose();
    this.lutPass.dispose();
    this.irradiancePass.dispose();
    this.downsample.dispose();
    if (this.lutTexture) {
      this.gl.deleteTexture(this.lutTexture.texture);
      this.gl.deleteFramebuffer(this.lutTexture.framebuffer);
    }
  }
}
