// The last step of every build, HDR or SDR: the ambient estimate of what was captured
// (AmbientSumsPass) and the extraction of radiance into the probe's RGBA16F cube, with
// the thesis's flat ambient fill (ExtractRadiancePass, thesis 4.5.3) or the hole fill
// (holeFill.ts: other maps' data, pull-push over an up/down prior).
import { AmbientSumsPass, type ExtractionInputs } from '../gpu/passes/ambientSums';
import { ExtractRadiancePass, type OtherData } from '../gpu/passes/extractRadiance';
import type { ReadRect } from '../gpu/fencedRead';
import type { GpuContext } from '../gpu/gpuContext';
import type { LayeredTarget } from '../gpu/targets';
import { type FillMethod, HoleFill } from './holeFill';

export class RadianceExtractor {
  private readonly ambient: AmbientSumsPass;
  private readonly extract: ExtractRadiancePass;
  private holeFill: HoleFill | null = null;

  /**
   * faceSize and fill: the capture's; a hole fill's passes are made now, so their shaders
   * compile when capture starts, not on the first build's frame (a shader status query is
   * a round trip: the compile-status queries then waited 544 ms there in a capture-on
   * replay on SwiftShader; program.ts now asks only for the link status).
   */
  constructor(
    private readonly gpu: GpuContext,
    faceSize?: number,
    fill: FillMethod = 'ambient',
  ) {
    this.ambient = new AmbientSumsPass(gpu);
    this.extract = new ExtractRadiancePass(gpu);
    if (fill !== 'ambient' && faceSize !== undefined) this.holeFill = new HoleFill(gpu, faceSize);
  }

  /** other: what the fill may take besides the probe's own data (ignored by 'ambient'). */
  run(inputs: ExtractionInputs, output: LayeredTarget, fill: FillMethod = 'ambient', other: OtherData = { previous: null, neighbours: [] }): void {
    this.ambient.run(inputs);
    if (fill === 'ambient') {
      this.extract.run(inputs, this.ambient.sums, output);
      return;
    }
    this.holeFill ??= new HoleFill(this.gpu, inputs.accumulation.size);
    this.holeFill.run(this.extract, inputs, this.ambient.sums, fill === 'shared' ? other : { ...other, neighbours: [] }, output);
  }

  /** The ambient colour of the last extraction, read now (6 texels; a synchronous read). */
  readAmbient(): [number, number, number] {
    return this.ambient.readAmbient();
  }

  /** The last extraction's ambient sums as a rectangle for a fenced read (ambientFromSums decodes it). */
  get ambientRect(): ReadRect {
    return this.ambient.sumsRect;
  }

  /** The last hole fill's prior coefficients as a rectangle for a fenced read, or null without a hole fill. */
  get priorRect(): ReadRect | null {
    return this.holeFill?.priorRect ?? null;
  }

  /** The last hole fill's prior (tests), or null before one. */
  lastPrior(): { alpha: [number, number, number]; beta: [number, number, number] } | null {
    return this.holeFill?.lastPrior() ?? null;
  }

  dispose(): void {
    this.ambient.dispose();
    this.extract.dispose();
    this.holeFill?.dispose();
  }
}
