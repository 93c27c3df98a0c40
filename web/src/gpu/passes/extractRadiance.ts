// GPU pass: the extraction of radiance from a build's accumulation (thesis 4.5.3,
// shaders/passes/extractRadiance.frag), either into a probe's RGBA16F cube with the
// thesis's flat ambient fill (the ambient colour from AmbientSumsPass, or a given one),
// or as the data layer of the hole fill (capture/holeFill.ts): own data, then the
// probe's previous map, then other probes' maps, with data coverage in alpha.
import frag from '../../../../shaders/passes/extractRadiance.frag?raw';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import type { LayeredTarget } from '../targets';
import { type ExtractionInputs, bindExtractionInputs } from './ambientSums';
import type { PlatformEstimate } from './fillPriorInput';

/** Other probes a data layer may read, at most (one sampler each). */
export const MAX_SHARED_NEIGHBOURS = 4;

/** What a probe's data layer takes where its own images have no data. */
export interface OtherData {
  /** The probe's previous map (RGB radiance, A coverage), or null. */
  previous: LayeredTarget | null;
  /** Other probes' maps with their weights (1 / distance^2, m^-2), at most MAX_SHARED_NEIGHBOURS. */
  neighbours: ReadonlyArray<{ map: LayeredTarget; weight: number }>;
  /** The platform's light estimate (WebXR: SH9 or the reflection cube), the prior of the holes when given (holeFill.ts). */
  platform?: PlatformEstimate | null;
}

const NEIGHBOUR_SAMPLERS = ['uNeighbour0', 'uNeighbour1', 'uNeighbour2', 'uNeighbour3'] as const;

export class ExtractRadiancePass extends FullscreenPass {
  /** Bound to unused cube samplers (a 1-texel zero cube: sampling nothing is well defined); the hole fill's passes bind it too. */
  readonly emptyCube: WebGLTexture;

  constructor(gpu: GpuContext) {
    super(gpu, 'extractRadiance', frag, { blend: null, textureUnits: [0, 1, 2, 3, 4, 5, 6, 7] });
    const gl = this.gl;
    this.emptyCube = gl.createTexture()!;
    const previous = gl.getParameter(gl.TEXTURE_BINDING_CUBE_MAP) as WebGLTexture | null;
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, this.emptyCube);
    gl.texStorage2D(gl.TEXTURE_CUBE_MAP, 1, gl.RGBA16F, 1, 1);
    for (let f = 0; f < 6; f++) gl.texSubImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, 0, 0, 1, 1, gl.RGBA, gl.FLOAT, new Float32Array(4));
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, previous);
  }

  /** ambientSums: AmbientSumsPass.sums of the same inputs; ambient: a colour to use instead. */
  run(inputs: ExtractionInputs, ambientSums: WebGLTexture, output: LayeredTarget, ambient: readonly [number, number, number] | null = null): void {
    this.draw(inputs, output, 0, ambientSums, ambient, null);
  }

  /** The hole fill's data layer into `output` (a face array of the accumulation's size). */
  runData(inputs: ExtractionInputs, ambientSums: WebGLTexture, other: OtherData, output: LayeredTarget): void {
    if (other.neighbours.length > MAX_SHARED_NEIGHBOURS) throw new Error(`at most ${MAX_SHARED_NEIGHBOURS} neighbour maps, got ${other.neighbours.length}`);
    this.draw(inputs, output, 1, ambientSums, null, other);
  }

  private draw(inputs: ExtractionInputs, output: LayeredTarget, mode: 0 | 1, ambientSums: WebGLTexture, ambient: readonly [number, number, number] | null, other: OtherData | null): void {
    const gl = this.gl;
    this.withState((p) => {
      bindExtractionInputs(gl, p, inputs);
      gl.uniform1i(p.uniform('uOutput'), mode);
      gl.uniform1f(p.uniform('uFaceSize'), output.size);
      this.bindTexture(2, gl.TEXTURE_2D, ambientSums, 'uAmbientSums');
      gl.uniform3fv(p.uniform('uAmbientOverride'), ambient ?? [0, 0, 0]);
      gl.uniform1i(p.uniform('uUseAmbientOverride'), ambient ? 1 : 0);
      this.bindTexture(3, gl.TEXTURE_CUBE_MAP, other?.previous?.texture ?? this.emptyCube, 'uPrevious');
      gl.uniform1f(p.uniform('uPreviousWeight'), other?.previous ? 1 : 0);
      const weights = [0, 0, 0, 0];
      NEIGHBOUR_SAMPLERS.forEach((name, k) => {
        const n = other?.neighbours[k];
        this.bindTexture(4 + k, gl.TEXTURE_CUBE_MAP, n?.map.texture ?? this.emptyCube, name);
        weights[k] = n ? n.weight : 0;
      });
      gl.uniform4fv(p.uniform('uNeighbourWeight'), weights);
      this.drawFaces(output.framebuffers, output.size);
    });
  }

  override dispose(): void {
    this.gl.deleteTexture(this.emptyCube);
  }
}
