// The HDR method (thesis 4.5.2-4.5.3): a kept frame is stored on the GPU (ImageStore); a
// build clears the shared accumulation targets, adds the probe's kept images a few per
// frame (Robertson weights, f^-1, exposure; projectAccumulate), then extracts radiance
// with the hole fill (holeFill.ts; the thesis's flat ambient colour as fill 'ambient').
// Far-field images (kept outside the capture radius) count with farField.ts's weight.
//
// Then the clipped sources (clippedSources.ts): texels clipped in every image marked,
// their light estimated into the map before its IBL, from the extraction's read-back
// (extractionReadback.ts: fenced, collected on a later frame). With the platform's light
// estimate as the fill's prior (live AR), the same read brings the map and the prior's
// scale for the platform's main light (platformMainLight.ts, placed by the session).
//
// Memory per probe at face size 128: up to 162 kept images of 320x240 RGBA8, 49.8 MB.
// Shared scratch for the build in progress: RGBA32F accumulation 1.57 MB + RGBA32F
// falloff and per-channel weights 1.57 MB + RGBA16F unclipped counts 0.79 MB.
import type { FrameDecision } from '../core/captureScheduler';
import type { LumicapCoreModule } from '../core/lumicap_core';
import type { GpuContext } from '../gpu/gpuContext';
import { ProjectAccumulatePass } from '../gpu/passes/projectAccumulate';
import { faceReadRects } from '../gpu/fencedRead';
import { ambientFromSums } from '../gpu/passes/ambientSums';
import { type LayeredTarget, createFaceArray, disposeTarget, readFaces } from '../gpu/targets';
import type { OtherData } from '../gpu/passes/extractRadiance';
import type { Frame } from '../sources/frame';
import type { CaptureOptions } from './captureOptions';
import type { CaptureStrategy, ExtractedMapRead } from './captureStrategy';
import { type ClippedSourceMode, type ClippedSourcesOfBuild, estimateClippedSources } from './clippedSources';
import { ExtractionReadback } from './extractionReadback';
import { farFieldWeight } from './farField';
import type { FillMethod } from './holeFill';
import type { ImageStore, StoredImage } from './imageStore';
import { RadianceExtractor } from './radianceExtractor';

export class HdrCapture implements CaptureStrategy {
  readonly mode = 'hdr';
  private readonly accumulate: ProjectAccumulatePass;
  private readonly extractor: RadianceExtractor;
  private images: readonly StoredImage[] = [];
  private next = 0;
  /** The clip flags and source estimates of the last extraction (null before one). */
  lastClipped: ClippedSourcesOfBuild | null = null;
  private ambient: [number, number, number] = [0, 0, 0];
  /** The last extraction's map as read back and the capture's scale of the platform's estimate (null: not read, no platform prior). */
  lastExtractedMap: ExtractedMapRead | null = null;
  /** The map extract() wrote, the clipped-source mode its read was requested for and whether it reads the platform's scale, until completeExtraction() finishes it. */
  private extracted: { output: LayeredTarget; mode: ClippedSourceMode; platform: boolean } | null = null;
  private readonly readback: ExtractionReadback;

  constructor(
    private readonly gpu: GpuContext,
    private readonly store: ImageStore,
    private readonly inverseResponse: WebGLTexture,
    private readonly options: CaptureOptions,
    private readonly captureRadiusMetres: number,
    private readonly core: LumicapCoreModule,
  ) {
    const gl = gpu.gl;
    const n = options.faceSize;
    this.accumulate = new ProjectAccumulatePass(gpu, createFaceArray(gl, n, gl.RGBA32F, 'accumulation'), createFaceArray(gl, n, gl.RGBA32F, 'falloff and weights'), createFaceArray(gl, n, gl.RGBA16F, 'unclipped counts'));
    this.extractor = new RadianceExtractor(gpu, options.faceSize, options.fill);
    this.readback = new ExtractionReadback(gl, options.extractionReadback);
  }

  onDecision(frame: Frame, d: FrameDecision): void {
    if (d.keep) this.store.store(frame, frame.index, d.probe, d.cone, d.distanceMetres);
  }

  beginBuild(_probe: number, images: readonly StoredImage[]): void {
    this.images = images;
    this.next = 0;
    this.accumulate.clear();
  }

  stepBuild(imageBudget: number): boolean {
    const o = this.options;
    for (let n = 0; n < imageBudget && this.next < this.images.length; n++, this.next++) {
      const img = this.images[this.next]!;
      const falloffPixels = Math.max(1, o.falloffFraction * Math.min(img.intrinsics.width, img.intrinsics.height));
      const imageWeight = farFieldWeight(img.distanceMetres, this.captureRadiusMetres);
      this.accumulate.accumulate(img, this.inverseResponse, { falloffPixels, falloffInWeights: o.falloffInWeights, distrustClipped: o.distrustClipped, imageWeight });
    }
    return this.next >= this.images.length;
  }

  extract(_probe: number, output: LayeredTarget, other: OtherData, fill: FillMethod = this.options.fill): void {
    const inputs = { mode: 'hdr' as const, accumulation: this.accumulate.accumulation, falloff: this.accumulate.falloff, perChannel: this.options.perChannelWeights, coverageGain: this.options.coverageGain };
    this.extractor.run(inputs, output, fill, other);
    this.images = [];
    // The counts are read before the next build clears them: the read is queued here, in order.
    const modelled = this.options.clippedSources === 'estimate';
    const priorRect = other.platform && fill !== 'ambient' ? this.extractor.priorRect : null;
    const platform = priorRect !== null;
    this.readback.request(() => [this.extractor.ambientRect, ...faceReadRects(this.accumulate.unclipped), ...(modelled || platform ? faceReadRects(output) : []), ...(priorRect ? [priorRect] : [])]);
    this.extracted = { output, mode: this.options.clippedSources, platform };
  }

  completeExtraction(): void {
    if (!this.extracted) throw new Error('completeExtraction without an extraction');
    const { output, mode, platform } = this.extracted; // what the read was requested for
    this.extracted = null;
    const gl = this.gpu.gl;
    const read = this.readback.collect();
    if (!read) {
      // 'sync' (the first version): the counts, and the map only when something is clipped, read now.
      this.ambient = this.extractor.readAmbient();
      const map = platform ? readFaces(gl, output) : null; // before the clipped sources are written, as the deferred read
      this.lastClipped = estimateClippedSources(gl, this.core, readFaces(gl, this.accumulate.unclipped), () => map ?? readFaces(gl, output), output, mode);
      this.lastExtractedMap = map ? { faces: map, platformScale: this.extractor.lastPrior()!.alpha } : null;
      return;
    }
    const [sums, ...faces] = read;
    this.ambient = ambientFromSums(sums!);
    this.lastClipped = estimateClippedSources(gl, this.core, faces.slice(0, 6), () => faces.slice(6, 12), output, mode);
    const k = platform ? faces[12]! : null; // texel 0: the platform's scale per channel
    this.lastExtractedMap = k ? { faces: faces.slice(6, 12), platformScale: [k[0]!, k[1]!, k[2]!] } : null;
  }

  get extractionReads(): { collected: number; waited: number } {
    return this.readback.stats;
  }

  get extractionFencePassed(): boolean {
    return this.readback.fencePassed;
  }

  /**
   * Rebuilding from fewer images than the core plans would throw away data the built map
   * holds, unless the fill takes the previous map where images are missing.
   */
  mayRebuildFrom(available: number, planned: number): boolean {
    return this.options.fill !== 'ambient' || available >= planned;
  }

  lastAmbient(): [number, number, number] {
    return this.ambient;
  }

  probeBytes(): number {
    return 0;
  }

  dropProbe(): void {}

  dispose(): void {
    const gl = this.gpu.gl;
    disposeTarget(gl, this.accumulate.accumulation);
    disposeTarget(gl, this.accumulate.falloff);
    disposeTarget(gl, this.accumulate.unclipped);
    this.accumulate.dispose();
    this.extractor.dispose();
    this.readback.dispose();
  }
}
