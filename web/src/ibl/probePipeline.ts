// A capture session and the split-sum lighting of its probes, together: what every
// source feeds (replay, synthetic, live AR, the eval's engines). The session's build
// queue runs the lighting's IBL work after each build (one prefilter face per frame).
import type { CaptureOptions } from '../capture/captureOptions';
import { CaptureSession } from '../capture/captureSession';
import type { FrameDecision } from '../core/captureScheduler';
import type { LumicapCoreModule, ProbeDistance } from '../core/lumicap_core';
import type { GpuContext } from '../gpu/gpuContext';
import type { Frame, SourceCapabilities } from '../sources/frame';
import type { CameraResponse } from '../sources/sessionSchema';
import type { IblProcessor, ProbeLighting } from './iblProcessor';
import { ProbeLightingSet } from './probeLighting';

export class ProbePipeline {
  readonly capture: CaptureSession;
  private readonly lighting: ProbeLightingSet;

  constructor(gpu: GpuContext, core: LumicapCoreModule, ibl: IblProcessor, response: CameraResponse | null, options: Partial<CaptureOptions> = {}) {
    this.lighting = new ProbeLightingSet(ibl);
    this.capture = new CaptureSession(gpu, core, response, options, this.lighting);
  }

  onFrame(frame: Frame, capabilities: SourceCapabilities): FrameDecision {
    return this.capture.onFrame(frame, capabilities);
  }

  /** The published lighting of a probe (null until its first build's IBL completes). */
  lightingOf(probe: number): ProbeLighting | null {
    return this.lighting.lightingOf(probe);
  }

  /** Called each time a probe's lighting is published or refreshed (after a build's IBL, after a restore). */
  set onLightingPublished(listener: ((probe: number) => void) | null) {
    this.lighting.onPublished = listener;
  }

  /** A lit probe's prefiltered specular levels with its compact sources baked in, read back (exports only: it stalls). */
  readSpecularLevels(probe: number): Array<{ size: number; faces: Float32Array[] }> | null {
    return this.lighting.readSpecularLevels(probe);
  }

  /** Probes whose lighting is published. */
  litProbes(): number[] {
    return this.lighting.litProbes();
  }

  nearestProbes(x: number, z: number, k: number): ProbeDistance[] {
    return this.capture.scheduler.nearestProbes(x, z, k);
  }

  restoreGpu(gpu: GpuContext, ibl: IblProcessor): void {
    this.lighting.restoreGpu(ibl);
    this.capture.restoreGpu(gpu);
  }

  dispose(): void {
    this.capture.dispose();
    this.lighting.dispose();
  }
}
