// What a capture session can be told: the method (HDR accumulation or the thesis's SDR
// baseline), sizes, the memory budget, time slicing, and the HDR refinements beyond the
// thesis (each selectable; THESIS_HDR restores the thesis as written, 4.5.2-4.5.3).
import type { ResponseModelData, SchedulerConfig } from '../core/lumicap_core';
import type { ClippedSourceMode } from './clippedSources';
import type { DriftModel } from './driftEstimator';
import { type ExtractionReadbackMode, MAX_EXTRACTION_WAIT_FRAMES } from './extractionReadback';
import type { FillMethod } from './holeFill';
import type { CpuCopyReadback } from './probeStore';

export type CaptureMode = 'hdr' | 'sdr';

export interface CaptureOptions {
  mode: CaptureMode;
  faceSize: number;
  imageMaxWidth: number;
  memoryBudgetBytes: number;
  /** Width of the linear border ramp of each image, as a fraction of its shorter side. */
  falloffFraction: number;
  /** Multiply Robertson weights by the border ramp (ours) or only use it for coverage (thesis listing 4.2). */
  falloffInWeights: boolean;
  /** Divide each channel by its own weight sum (Robertson; ours) or by the channel mean (thesis eq. 4.6). */
  perChannelWeights: boolean;
  /** Clipped (255) or black (0) values get almost no weight (ours) or the plain Robertson weight (thesis). */
  distrustClipped: boolean;
  /** Coverage (the blend towards ambient) = clamp(gain x summed falloff): 1 is the thesis, ours 4. */
  coverageGain: number;
  /**
   * What a probe's map shows where its own images have no data (holeFill.ts): 'shared'
   * (ours: its previous map, the session's other probes, then pull-push over an up/down
   * prior), 'pull-push' (the same without other probes), 'ambient' (the thesis's flat
   * mean colour, 4.5.3).
   */
  fill: FillMethod;
  /**
   * In live AR with WebXR light estimation, what of the platform's estimate the capture
   * uses, always brought to the capture's scale by a fit on its data: 'reflection'
   * (default) its reflection cube map as the prior of the holes (its SH9 until a cube
   * comes) and its main light where the camera has not looked (platformMainLight.ts);
   * 'sh' its SH9 as the prior only (the first version); 'off' neither (the up/down fit to
   * the data). Ignored by fill 'ambient'.
   */
  platformEstimate: PlatformEstimateUse;
  /** Images accumulated per frame while a build runs (time slicing: rendering never stalls). */
  buildImagesPerFrame: number;
  /**
   * Exposure (and the response) when the source does not give them, as on a phone:
   * 'pixels' estimates them from the kept images' overlaps (pixelRadiometry.ts; ours);
   * 'none' takes t = 1 and the session's response or sRGB (what the thesis could do with
   * ARCore-controlled frames, 4.3). Frames with exposure times use them either way.
   */
  radiometry: 'pixels' | 'none';
  /** The response prior of the self-calibration (its exponent is fixed by it): sRGB when null, else a calibration from a bracket. */
  responsePrior: ResponseModelData | null;
  /**
   * With a bracket calibration as the prior: also re-solve the response from the overlaps
   * (true), or hold the calibrated curve and solve exposures only (false). Measured in
   * `npm run eval` (four auto scenes): the calibrated curve 0.003..0.033 log RMSE of
   * f^-1 per channel, re-solved over it 0.013..0.058; a bracket measures the curve
   * directly, overlaps only through exposure ratios.
   */
  resolveCalibratedResponse: boolean;
  /**
   * Where the radiometry solves run (issue #16): 'worker' (the core's worker, its answer
   * applied on a later frame, between builds; a build whose images are not in the last
   * solve waits for one) or 'main' (on the main thread, at once: the first version, for
   * comparison). The per-frame exposure estimate runs on the main thread either way (it
   * feeds the same frame's decision, and calls no OpenCV).
   */
  radiometryThread: 'worker' | 'main';
  /**
   * How each built map's CPU copy (for a lost context) is read back: 'async' (a pixel
   * buffer and a fence, read once the fence has passed; the default) or 'sync' (six
   * readPixels on the frame the build's IBL completes, the first version).
   * `npm run bench -- --only copies` compares the two in one run: on SwiftShader, two runs,
   * the synchronous copy took at most 951-1216 ms of a frame, the asynchronous one 187-284
   * ms (probeStore.ts says why both wait).
   */
  cpuCopyReadback: CpuCopyReadback;
  /**
   * When a build's extraction reads back what the CPU needs (the ambient colour, the clip
   * counts and the map for clipped-source estimation): 'deferred' (a fenced read
   * collected on a later frame, see extractionReadFrames; the default) or 'sync' (read on
   * the extraction's frame, the first version). `npm run bench -- --only copies` times the
   * builds' frames with both (extractionReadback.ts).
   */
  extractionReadback: ExtractionReadbackMode;
  /**
   * When a deferred extraction read is collected: null (the default) on the first frame
   * after its fence has passed (at most MAX_EXTRACTION_WAIT_FRAMES after the extraction),
   * or exactly this many frames after the extraction, fence or not (the eval's
   * EVAL_EXTRACTION_READ_FRAMES: builds then finish on the same frames on any machine).
   */
  extractionReadFrames: number | null;
  /**
   * Texels clipped in every image (a sun, a bare bulb): 'estimate' (ours) models each
   * compact clipped region as a disc with a circumsolar aureole fitted to its unclipped
   * surround (clippedSources.ts); 'off' keeps the clip level, a lower bound (the thesis).
   */
  clippedSources: ClippedSourceMode;
  /**
   * Pose-drift correction (HDR; driftCorrection.ts): each kept image registered to its
   * probe's map in a worker, a filtered drift applied to every image and frame (ours);
   * false takes the tracker's poses as they come (the thesis).
   */
  driftCorrection: boolean;
  /**
   * How the drift correction combines its registrations (driftEstimator.ts): 'graph'
   * (default: every image's jitter a state, so registrations aligned with the same images
   * share their error; images without a registration of their own are registered to
   * later versions of their map) or 'independent' (each registration's noise its own, a
   * 2-state drift filter: the first model, kept to compare). The eval has the graph's
   * used orientation error, median and p90, lower on all eight auto scenes (README,
   * Pose-drift correction).
   */
  driftModel: DriftModel;
  scheduler: Partial<SchedulerConfig>;
}

/** What of WebXR's light estimate the capture uses (CaptureOptions.platformEstimate). */
export type PlatformEstimateUse = 'reflection' | 'sh' | 'off';

export const DEFAULT_CAPTURE: CaptureOptions = {
  mode: 'hdr',
  faceSize: 128,
  imageMaxWidth: 320,
  memoryBudgetBytes: 256 * 1024 * 1024,
  falloffFraction: 0.1,
  falloffInWeights: true,
  perChannelWeights: true,
  distrustClipped: true,
  coverageGain: 4,
  fill: 'shared',
  platformEstimate: 'reflection',
  buildImagesPerFrame: 24,
  radiometry: 'pixels',
  responsePrior: null,
  resolveCalibratedResponse: false,
  radiometryThread: 'worker',
  cpuCopyReadback: 'async',
  extractionReadback: 'deferred',
  extractionReadFrames: null,
  clippedSources: 'estimate',
  driftCorrection: true,
  driftModel: 'graph',
  scheduler: {},
};

/** The thesis's capture decisions (3.3.2, 3.3.4): frames only within the capture radius, the first build at N ready cones. */
const THESIS_SCHEDULER: Partial<SchedulerConfig> = { farFieldFrames: false, firstBuildSeconds: Number.POSITIVE_INFINITY };

/** The thesis's HDR method as written (3.3.2, 4.5.2-4.5.3), selectable for comparison: strict capture radius, N ready cones, flat ambient fill. */
export const THESIS_HDR: Partial<CaptureOptions> = { falloffInWeights: false, perChannelWeights: false, distrustClipped: false, coverageGain: 1, fill: 'ambient', clippedSources: 'off', driftCorrection: false, scheduler: THESIS_SCHEDULER };

/** The thesis's SDR baseline as written (4.4): strict capture radius, N ready cones, flat ambient fill. */
export const THESIS_SDR: Partial<CaptureOptions> = { mode: 'sdr', fill: 'ambient', driftCorrection: false, scheduler: THESIS_SCHEDULER };

export function resolveCaptureOptions(options: Partial<CaptureOptions>): CaptureOptions {
  const o = { ...DEFAULT_CAPTURE, ...options };
  if (o.faceSize < 32 || o.faceSize > 512) throw new Error(`face size ${o.faceSize} is outside 32..512`);
  if (o.extractionReadFrames !== null && !(Number.isInteger(o.extractionReadFrames) && o.extractionReadFrames >= 1 && o.extractionReadFrames <= MAX_EXTRACTION_WAIT_FRAMES)) throw new Error(`extractionReadFrames is null or an integer in 1..${MAX_EXTRACTION_WAIT_FRAMES}, got ${o.extractionReadFrames}`);
  if (!['reflection', 'sh', 'off'].includes(o.platformEstimate)) throw new Error(`platformEstimate is 'reflection', 'sh' or 'off', got ${String(o.platformEstimate)}`);
  if (o.extractionReadback !== 'deferred' && o.extractionReadback !== 'sync') throw new Error(`extractionReadback is 'deferred' or 'sync', got ${String(o.extractionReadback)}`);
  return o;
}
