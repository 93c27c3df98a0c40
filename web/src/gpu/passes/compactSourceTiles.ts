// GPU pass: compact sources, step 1 of 3 (shaders/passes/compactSourceTiles.frag): each
// tile's excess over the threshold (power, weight, weighted direction), from level 0 of a
// radiance cube whose mip chain is made.
import frag from '../../../../shaders/passes/compactSourceTiles.frag?raw';
import { COMPACT_SOURCE_TILES } from '../../common/compactSources';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { type LayeredTarget, createFloatTarget2D } from '../targets';

/** Texels as stored, for exact per-texel sums: nearest within a level, the level asked for. */
export function createTexelSampler(gl: WebGL2RenderingContext): WebGLSampler {
  const s = gl.createSampler()!;
  gl.samplerParameteri(s, gl.TEXTURE_MIN_FILTER, gl.NEAREST_MIPMAP_NEAREST);
  gl.samplerParameteri(s, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.samplerParameteri(s, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.samplerParameteri(s, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  return s;
}

export class CompactSourceTilesPass extends FullscreenPass {
  readonly width = 2 * 6 * COMPACT_SOURCE_TILES;
  readonly height = COMPACT_SOURCE_TILES;
  private readonly target: { texture: WebGLTexture; framebuffer: WebGLFramebuffer };
  private readonly sampler: WebGLSampler;

  constructor(gpu: GpuContext) {
    super(gpu, 'compactSourceTiles', frag, { blend: null, textureUnits: [0] });
    this.target = createFloatTarget2D(this.gl, this.width, this.height);
    this.sampler = createTexelSampler(this.gl);
  }

  /** The tiles of `radiance` (its mips made); the returned texture is this pass's, overwritten by the next run. */
  run(radiance: LayeredTarget): WebGLTexture {
    const gl = this.gl;
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, radiance.texture, 'uRadiance');
      gl.bindSampler(0, this.sampler);
      gl.uniform1i(p.uniform('uSize'), radiance.size);
      gl.uniform1f(p.uniform('uTopLod'), Math.log2(radiance.size));
      this.drawInto(this.target.framebuffer, [0, 0, this.width, this.height]);
      gl.bindSampler(0, null);
    });
    return this.target.texture;
  }

  override dispose(): void {
    this.gl.deleteTexture(this.target.texture);
    this.gl.deleteFramebuffer(this.target.framebuffer);
    this.gl.deleteSampler(this.sampler);
  }
}
