// Whole sessions through a capture in the lab, without the app's view: the frames of a
// synthetic session (given as the app's URL parameters) or of any source, in order,
// through a ProbePipeline, its pending builds finished at the end.
import type { CaptureOptions } from '../capture/captureOptions';
import { EVAL_EXTRACTION_READ_FRAMES } from '../capture/extractionReadback';
import type { LumicapCoreModule } from '../core/lumicap_core';
import type { GpuContext } from '../gpu/gpuContext';
import type { IblProcessor } from '../ibl/iblProcessor';
import { ProbePipeline } from '../ibl/probePipeline';
import { releaseFrame } from '../sources/frame';
import type { FrameSource } from '../sources/frameSource';
import { syntheticConfigFromParams } from '../sources/synthetic/configFromParams';
import { SyntheticSource } from '../sources/synthetic/syntheticSource';

export async function syntheticSourceFromQuery(gpu: GpuContext, query: string): Promise<SyntheticSource> {
  const { config, trajectory } = syntheticConfigFromParams(new URLSearchParams(query));
  return SyntheticSource.create(gpu, config, trajectory);
}

/**
 * Every frame of `source` through a new pipeline; the caller disposes it. Builds finish
 * a fixed number of frames after their extraction, as in the eval (not once the GPU has
 * passed the read's fence), unless `options` says otherwise: tests do not depend on the
 * GPU's timing.
 */
export async function captureSource(gpu: GpuContext, core: LumicapCoreModule, ibl: IblProcessor, source: FrameSource, options: Partial<CaptureOptions>): Promise<ProbePipeline> {
  const pipeline = new ProbePipeline(gpu, core, ibl, source.cameraResponse, { extractionReadFrames: EVAL_EXTRACTION_READ_FRAMES, ...options });
  for (let i = 0; i < source.frameCount; i++) {
    const frame = await source.frame(i);
    pipeline.onFrame(frame, source.capabilities);
    releaseFrame(frame);
    // Each drift registration applied before the next frame, as the eval does: the
    // result does not depend on the worker's timing.
    await pipeline.capture.settleDrift();
    await pipeline.capture.settleRadiometry();
  }
  await pipeline.capture.settleRadiometry(true);
  pipeline.capture.finishPendingWork();
  return pipeline;
}
