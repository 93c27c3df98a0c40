// Whole-sphere maps from partial data, the last step of every build (beyond thesis
// 4.5.3, whose flat ambient colour stays selectable as fill 'ambient'):
//   1. data layer (ExtractRadiancePass.runData): the probe's own radiance, and where it
//      lacks data its previous map (what evicted or lost images left), then the
//      session's other probes (fill 'shared': distant light, weighted 1 / d^2);
//   2. a prior for what no data is near (FillPriorSums, FillPriorSolve): fitted to the
//      data, P(y) = alpha + beta y per channel (up/down), bounded, mean-preserving; or,
//      in live AR, the platform's estimate (WebXR's reflection cube map, else its SH9)
//      brought to the capture's scale per channel by a fit on the data;
//   3. pull-push (Gortler et al. 1996) of the ratio data / prior over a half-size
//      pyramid (FillPull within faces, FillPush through the cube sampler: seamless),
//      so a hole takes the colour and brightness of its surroundings at the scale of
//      the hole, and the prior's shape where nothing is near;
//   4. composite into the probe's map (FillComposite): mix(fill, data, data coverage),
//      alpha = data coverage ("effective coverage": data from any probe).
// All on the GPU in the build's extraction frame: no readback.
//
// Scratch (shared by builds, one at a time), face 128: data layer RGBA16F 0.79 MB,
// pyramid RGBA32F 0.52 MB, pushed cube RGBA16F 0.26 MB.
import type { ExtractionInputs } from '../gpu/passes/ambientSums';
import { type ExtractRadiancePass, type OtherData } from '../gpu/passes/extractRadiance';
import { FillCompositePass } from '../gpu/passes/fillComposite';
import { FillPriorSolvePass } from '../gpu/passes/fillPriorSolve';
import { FillPriorSumsPass } from '../gpu/passes/fillPriorSums';
import { FillPullPass } from '../gpu/passes/fillPull';
import { FillPushPass } from '../gpu/passes/fillPush';
import type { ReadRect } from '../gpu/fencedRead';
import type { GpuContext } from '../gpu/gpuContext';
import { type LayeredTarget, type MipChainTarget, createCubeMipChain, createFaceArray, disposeMipChain, disposeTarget } from '../gpu/targets';

/**
 * 'ambient': the thesis's flat mean colour (4.5.3); 'pull-push': own data and the
 * probe's previous map, holes by pull-push over an up/down prior; 'shared': the same
 * with the other probes' maps first (default).
 */
export type FillMethod = 'ambient' | 'pull-push' | 'shared';

export class HoleFill {
  private readonly data: LayeredTarget;
  private readonly pulled: LayeredTarget[];
  private readonly pushed: MipChainTarget;
  private readonly sums: FillPriorSumsPass;
  private readonly solve: FillPriorSolvePass;
  private readonly pull: FillPullPass;
  private readonly push: FillPushPass;
  private readonly composite: FillCompositePass;

  constructor(
    private readonly gpu: GpuContext,
    faceSize: number,
  ) {
    const gl = gpu.gl;
    const levels = Math.log2(faceSize); // half size down to 1 texel per face
    this.data = createFaceArray(gl, faceSize, gl.RGBA16F, 'fill data');
    this.pulled = Array.from({ length: levels }, (_, k) => createFaceArray(gl, faceSize >> (k + 1), gl.RGBA32F, `fill pyramid ${k}`));
    this.pushed = createCubeMipChain(gl, faceSize / 2, levels, gl.RGBA16F, 'fill pushed');
    this.sums = new FillPriorSumsPass(gpu);
    this.solve = new FillPriorSolvePass(gpu);
    this.pull = new FillPullPass(gpu);
    this.push = new FillPushPass(gpu);
    this.composite = new FillCompositePass(gpu);
  }

  /** The whole fill into `output` (the probe's cube; it may be `other.previous` itself). */
  run(extract: ExtractRadiancePass, inputs: ExtractionInputs, ambientSums: WebGLTexture, other: OtherData, output: LayeredTarget): void {
    const platform = other.platform ?? null;
    extract.runData(inputs, ambientSums, other, this.data);
    this.sums.run(this.data, platform, extract.emptyCube);
    this.solve.run(this.sums.sums, platform !== null);
    const prior = { coefficients: this.solve.coefficients, platform, emptyCube: extract.emptyCube };
    this.pull.run(this.data, prior, this.pulled);
    this.push.run(this.pulled, this.pushed);
    this.composite.run(this.data, prior, this.pushed, output);
  }

  /** The last prior's coefficients as a rectangle for a fenced read (2 x 1: alpha or k, beta). */
  get priorRect(): ReadRect {
    return this.solve.coefficientsRect;
  }

  /** The last prior fitted: alpha, beta (fitted) or k, 0 (platform) (reads back 2 texels: tests). */
  lastPrior(): { alpha: [number, number, number]; beta: [number, number, number] } {
    return this.solve.read();
  }

  get scratchBytes(): number {
    return this.data.bytes + this.pulled.reduce((n, t) => n + t.bytes, 0) + this.pushed.bytes;
  }

  dispose(): void {
    const gl = this.gpu.gl;
    disposeTarget(gl, this.data);
    for (const t of this.pulled) disposeTarget(gl, t);
    disposeMipChain(gl, this.pushed);
    for (const p of [this.sums, this.solve, this.pull, this.push, this.composite]) p.dispose();
  }
}
