// The thesis's SDR baseline (4.4): every frame inside a probe's capture radius is
// projected into the probe's SDR target as it comes, first value wins (projectSdr); a
// build only extracts it (ambient fill where nothing was written). Per probe at face
// 128: an RGBA16F SDR target of 0.79 MB.
import type { FrameDecision } from '../core/captureScheduler';
import type { GpuContext } from '../gpu/gpuContext';
import { ambientFromSums } from '../gpu/passes/ambientSums';
import { ProjectSdrPass } from '../gpu/passes/projectSdr';
import { type LayeredTarget, createFaceArray, disposeTarget } from '../gpu/targets';
import type { OtherData } from '../gpu/passes/extractRadiance';
import type { Frame } from '../sources/frame';
import type { CaptureOptions } from './captureOptions';
import type { CaptureStrategy } from './captureStrategy';
import { ExtractionReadback } from './extractionReadback';
import type { FillMethod } from './holeFill';
import type { ImageStore } from './imageStore';
import { RadianceExtractor } from './radianceExtractor';

/** Image id of the transient copy a frame gets while it is projected. */
const TRANSIENT_IMAGE = -1;

export class SdrCapture implements CaptureStrategy {
  readonly mode = 'sdr';
  readonly lastClipped = null;
  readonly lastExtractedMap = null;
  private readonly project: ProjectSdrPass;
  private readonly extractor: RadianceExtractor;
  private readonly targets = new Map<number, LayeredTarget>();
  private ambient: [number, number, number] = [0, 0, 0];
  private readonly readback: ExtractionReadback;

  constructor(
    private readonly gpu: GpuContext,
    private readonly store: ImageStore,
    private readonly inverseResponse: WebGLTexture,
    private readonly options: CaptureOptions,
  ) {
    this.project = new ProjectSdrPass(gpu);
    this.extractor = new RadianceExtractor(gpu, options.faceSize, options.fill);
    this.readback = new ExtractionReadback(gpu.gl, options.extractionReadback);
  }

  onDecision(frame: Frame, d: FrameDecision): void {
    if (!d.inRadius) return;
    const gl = this.gpu.gl;
    let target = this.targets.get(d.probe);
    if (!target) {
      // New WebGL textures start zeroed: alpha 0 marks every texel as not yet written.
      target = createFaceArray(gl, this.options.faceSize, gl.RGBA16F, `sdr ${d.probe}`);
      this.targets.set(d.probe, target);
    }
    const image = this.store.store(frame, TRANSIENT_IMAGE, d.probe, -1);
    this.project.project(target, image, this.inverseResponse);
    this.store.release(TRANSIENT_IMAGE);
  }

  beginBuild(): void {}

  stepBuild(): boolean {
    return true;
  }

  extract(probe: number, output: LayeredTarget, other: OtherData, fill: FillMethod = this.options.fill): void {
    const target = this.targets.get(probe);
    if (target) this.extractor.run({ mode: 'sdr', accumulation: target, falloff: null, perChannel: true, coverageGain: this.options.coverageGain }, output, fill, other);
    this.readback.request(() => [this.extractor.ambientRect]);
  }

  completeExtraction(): void {
    const read = this.readback.collect();
    this.ambient = read ? ambientFromSums(read[0]!) : this.extractor.readAmbient();
  }

  /** Builds only read the SDR target: kept images are not used. */
  mayRebuildFrom(): boolean {
    return true;
  }

  lastAmbient(): [number, number, number] {
    return this.ambient;
  }

  get extractionReads(): { collected: number; waited: number } {
    return this.readback.stats;
  }

  get extractionFencePassed(): boolean {
    return this.readback.fencePassed;
  }

  probeBytes(probe: number): number {
    return this.targets.get(probe)?.bytes ?? 0;
  }

  dropProbe(probe: number): void {
    const t = this.targets.get(probe);
    if (t) disposeTarget(this.gpu.gl, t);
    this.targets.delete(probe);
  }

  dispose(): void {
    for (const t of this.targets.values()) disposeTarget(this.gpu.gl, t);
    this.targets.clear();
    this.project.dispose();
    this.extractor.dispose();
    this.readback.dispose();
  }
}
