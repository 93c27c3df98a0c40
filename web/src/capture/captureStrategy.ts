// How a capture method turns frames into a probe's radiance map. The session (capture
// Session.ts) runs the core's decision for every frame and the build schedule; a
// strategy does the method's part:
//   hdr (thesis 4.5, hdrCapture.ts): kept images are stored; a build accumulates them
//        (Robertson weights, f^-1, exposure) a few per frame, then extracts;
//   sdr (thesis 4.4, sdrCapture.ts): every frame inside a probe's capture radius is
//        projected into the probe's SDR target as it comes; a build only extracts.
import type { FrameDecision } from '../core/captureScheduler';
import type { LayeredTarget } from '../gpu/targets';
import type { OtherData } from '../gpu/passes/extractRadiance';
import type { Frame } from '../sources/frame';
import type { CaptureMode } from './captureOptions';
import type { ClippedSourcesOfBuild } from './clippedSources';
import type { FillMethod } from './holeFill';
import type { StoredImage } from './imageStore';

/** A build's map as its extraction read it back (before clipped sources were written). */
export interface ExtractedMapRead {
  /** Six faces, RGBA (A = effective coverage). */
  faces: readonly Float32Array[];
  /** k per channel: the capture's scale of the platform's estimate (fillPriorSolve.frag). */
  platformScale: [number, number, number];
}

export interface CaptureStrategy {
  readonly mode: CaptureMode;
  /** After the core's decision for a frame (status ok). */
  onDecision(frame: Frame, d: FrameDecision): void;
  /** A build of `probe` begins with these stored images (HDR accumulates them). */
  beginBuild(probe: number, images: readonly StoredImage[]): void;
  /** Accumulates up to `imageBudget` more images; true when all are in. */
  stepBuild(imageBudget: number): boolean;
  /**
   * Writes the build's radiance (and coverage) into `output`, filling holes per the
   * options (other: what the fill may take), and queues what the build needs on the CPU
   * (the ambient; HDR: the clip counts). completeExtraction() must follow before the next
   * extraction.
   */
  extract(probe: number, output: LayeredTarget, other: OtherData, fill?: FillMethod): void;
  /**
   * Takes what extract() queued and finishes the map (HDR: the clipped sources written
   * into it). With extractionReadback 'deferred' the read was fenced and this waits only
   * if the GPU has not passed the fence yet; 'sync' reads here (the first version).
   */
  completeExtraction(): void;
  /** Whether a build from `available` of `planned` images may replace a built map. */
  mayRebuildFrom(available: number, planned: number): boolean;
  /** The ambient colour of the last completed extraction ([0, 0, 0] before one). */
  lastAmbient(): [number, number, number];
  /** Deferred extraction reads collected, and how many had to wait for the GPU. */
  readonly extractionReads: { collected: number; waited: number };
  /** Whether the deferred read extract() queued has its fence passed (false in 'sync' and without one). */
  readonly extractionFencePassed: boolean;
  /** The last extraction's clip flags and clipped-source estimates (null: none, or SDR, whose frames are not kept). */
  readonly lastClipped: ClippedSourcesOfBuild | null;
  /** The last extraction's map as read back, with the platform's scale, when the platform's estimate was the prior (HDR; null otherwise). */
  readonly lastExtractedMap: ExtractedMapRead | null;
  /** GPU bytes the method holds for a probe beyond its radiance map (SDR target). */
  probeBytes(probe: number): number;
  /** The probe's map went over the memory budget: free the method's data of it. */
  dropProbe(probe: number): void;
  dispose(): void;
}
