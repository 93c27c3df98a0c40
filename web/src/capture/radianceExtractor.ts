// The last step of every build, HDR or SDR: the ambient estimate of what was captured
// (AmbientSumsPass) and the extraction of radiance with ambient fill into the probe's
// RGBA16F cube (ExtractRadiancePass, thesis 4.5.3).
import { AmbientSumsPass, type ExtractionInputs } from '../gpu/passes/ambientSums';
import { ExtractRadiancePass } from '../gpu/passes/extractRadiance';
import type { GpuContext } from '../gpu/gpuContext';
import type { LayeredTarget } from '../gpu/targets';

export class RadianceExtractor {
  private readonly ambient: AmbientSumsPass;
  private readonly extract: ExtractRadiancePass;

  constructor(gpu: GpuContext) {
    this.ambient = new AmbientSumsPass(gpu);
    this.extract = new ExtractRadiancePass(gpu);
  }

  run(inputs: ExtractionInputs, output: LayeredTarget): void {
    this.ambient.run(inputs);
    this.extract.run(inputs, this.ambient.sums, output);
  }

  /** The ambient colour of the last extraction (reads back 6 texels). */
  lastAmbient(): [number, number, number] {
    return this.ambient.readAmbient();
  }

  dispose(): void {
    this.ambient.dispose();
    this.extract.dispose();
  }
}
