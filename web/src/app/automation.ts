// The page's public automation API, window.lumicap: what the end-to-end tests and the
// benchmark drive, read-only snapshots and a few commands, so nothing outside the app
// reaches into its internals. Waiting is on events or document.body.dataset signals
// (ready, playback, ar), never on sleeps: the app's own clock is the frames it shows.
import { toBase64 } from '../common/base64';
import type { ExportFormat } from '../export/probeExport';
import type { CoreEnums } from '../core/lumicap_core';
import type { SelfCheckResult } from '../core/selfCheck';
import type { GpuCapabilities } from '../gpu/capabilities';
import { CUBE_FACES, readFace } from '../gpu/targets';
import { sourceFromUrl } from '../sources/sourceFromUrl';
import type { AppController, AppEvent, ObjectCoverageSample } from './appController';
import type { LiveArSession, LiveStatus } from './liveArSession';

export interface AppSnapshot {
  framesShown: number;
  /** The frame clock (session seconds shown), which times the cross-fade to captured light. */
  clockSeconds: number;
  /** loop: playback starts again after the last frame (the bundled demo); loops: how often it has. */
  source: { kind: string; label: string; frameCount: number; position: number; playing: boolean; loop: boolean; loops: number } | null;
  capture: {
    mode: 'hdr' | 'sdr';
    /** Builds finished, in order. */
    builds: Array<{ probe: number; images: number }>;
    /** Probes whose lighting is published (what the object can be lit by). */
    litProbes: number[];
    /** Probes whose radiance map could come back after a lost context. */
    savedProbes: number;
    /** CPU copies of maps made so far, and the count at the last write kept for the next visit (null: none). */
    cpuCopies: number;
    keptCopies: number | null;
    /** CPU copies of built maps still on their way from the GPU (collected on later frames). */
    pendingCopies: number;
    /** The longest one frame spent copying maps to the CPU (ms), and by step (request: readPixels; read and convert: 'async' only). */
    longestCopyMs: number;
    longestCopyStepMs: { request: number; read: number; convert: number };
    /** Builds' extractions: the longest 'extract' step (passes, read request) and 'finish' step (read-back, clipped sources) in ms, and the deferred reads collected and those that waited for the GPU. */
    extraction: { longestStepMs: { extract: number; finish: number }; reads: { collected: number; waited: number } };
    probeCount: number;
    keptImages: number;
    /** The probe being built now (over several frames), and the one whose IBL is being processed; null: none. */
    building: number | null;
    processingIbl: number | null;
    /** The pose-drift correction (null: off): registrations accepted and refused, the yaw estimate (degrees), a worker failure. */
    drift: { registered: number; refused: number; yawDegrees: number; workerFailure: string | null; description: string } | null;
  } | null;
  /** The placed object: its name, the loader's warnings and its animation (the clip played, playing or paused); null when none is loaded. */
  model: { name: string; warnings: string[]; animation: { clip: string; playing: boolean } | null } | null;
  /** Where the object stands (world metres), null until placed. */
  anchor: [number, number, number] | null;
  /** Which light the object got in the last frame drawn. */
  lighting: string;
  gpu: { lost: boolean; restores: number };
  groundTruth: boolean;
  /** The response prior of the capture: its origin ('session bracket', 'device' or 'none': sRGB) and what happened. */
  calibration: { origin: string; message: string };
  /** Exposures and response from the pixels (sources without them), null otherwise. */
  radiometry: { solves: number; images: number; responseSolved: boolean; exposureSpanStops: number; message: string; solvesOn: 'worker' | 'main'; workerFailure: string | null } | null;
  /**
   * Calls of the main thread's core into its OpenCV entry points so far
   * (opencv_entries.h): the start-up self-check's one alignEcc; the capture's
   * registrations, radiometry solves and calibration run in the core's worker (issue #16).
   */
  mainThreadOpenCvCalls: number;
}

export interface MemorySnapshot {
  /** The wasm core's heap (bytes; it grows and never shrinks). */
  wasmHeapBytes: number;
  /** GPU bytes of kept images and of built maps (with what depends on them), by the capture's budget accounting. */
  captureBytes: { images: number; maps: number } | null;
  budgetBytes: number | null;
  /** How often the budget took a probe's images, and a map. */
  evictions: { images: number; maps: number } | null;
}

export interface LumicapPageApi {
  readonly version: 1;
  readonly gpu: GpuCapabilities;
  readonly selfCheck: SelfCheckResult;
  runSelfCheck(size: number, seed: number): SelfCheckResult;
  readonly enums: CoreEnums;
  state(): AppSnapshot;
  /** Calls `listener` after each such event; returns the unsubscribe function. */
  on(event: AppEvent, listener: () => void): () => void;
  player: { play(): void; pause(): void; seek(index: number): Promise<void>; setLoop(on: boolean): void };
  /** A probe's radiance map: six float RGBA faces, base64 (tests compare maps texel for texel). */
  probeMap(probe: number): string[] | null;
  /** Builds a probe now from every image kept so far, its IBL included. */
  buildNow(probe: number): void;
  /** Waits for the CPU copies of built maps in flight (before losing a context on purpose). */
  flushCpuCopies(): void;
  /** The running live AR session's status, or null. */
  live(): LiveStatus | null;
  /** Opens the source a page URL's query names (?synthetic=... or ?session=...), as loading the page with it would. */
  open(search: string, options?: { speed?: 'max' | number; loop?: boolean }): Promise<void>;
  /**
   * The capture's lighting as files (base64): 'zip' every lit probe in every format with
   * sidecars, or one format of the probe lighting the object. Rejects when no probe is lit.
   */
  exportLighting(what: 'zip' | ExportFormat): Promise<{ name: string; base64: string }>;
  /** Memory by the app's own accounting (the soak samples it). */
  memory(): MemorySnapshot;
  /**
   * Loads the glTF object to place, as ?model= does; resolves to the loader's warnings
   * (what it drew differently or left out), rejects with the message the page would show.
   */
  loadModel(url: string): Promise<string[]>;
  /** Test instruments, off unless asked for (they cost time per frame). */
  debug: {
    /** From now on, count the pixels the placed object covers in each shown frame (on: clears the log). */
    recordObjectCoverage(on: boolean): void;
    /** Per shown frame since recording began: its index, time and the object's share of the view (0..1); null when not recording. */
    objectCoverage(): ObjectCoverageSample[] | null;
    /** Map-copy steps done on frames so far (0 without capture): a frame during which it grows did copy work (the bench's copy frames). */
    cpuCopySteps(): number;
    /** Extraction steps done so far (0 without capture): a frame during which it grows extracted a build or finished one (the bench's build frames). */
    extractionSteps(): number;
  };
}


export function automationApi(
  app: AppController,
  fixed: { gpu: GpuCapabilities; selfCheck: SelfCheckResult; runSelfCheck(size: number, seed: number): SelfCheckResult; enums: CoreEnums; wasmHeapBytes: () => number; openCvCalls: () => number },
  live: () => LiveArSession | null,
): LumicapPageApi {
  const { wasmHeapBytes, openCvCalls, ...facts } = fixed;
  return {
    version: 1,
    ...facts,
    state(): AppSnapshot {
      const player = app.currentPlayer;
      const pipeline = app.capture;
      const capture = pipeline?.capture;
      return {
        framesShown: app.framesShown,
        clockSeconds: app.clockSeconds,
        source: player ? { kind: player.source.kind, label: player.source.label, frameCount: player.source.frameCount, position: player.position, playing: player.isPlaying, loop: player.loop, loops: player.loops } : null,
        capture: capture
          ? {
              mode: capture.options.mode,
              builds: capture.completedBuilds.map((b) => ({ probe: b.probe, images: b.images })),
              litProbes: pipeline!.litProbes(),
              savedProbes: capture.savedProbeCount,
              cpuCopies: capture.cpuCopiesMade,
              keptCopies: app.keptCopies,
              pendingCopies: capture.pendingCpuCopies,
              longestCopyMs: capture.cpuCopyTiming.longestMs,
              longestCopyStepMs: capture.cpuCopyTiming.longestStepMs,
              extraction: (({ longestStepMs, reads }) => ({ longestStepMs, reads }))(capture.extractionTiming),
              probeCount: capture.scheduler.probeCount(),
              keptImages: capture.imageCount,
              building: capture.work.building,
              processingIbl: capture.work.processingIbl,
              drift: capture.driftState
                ? { registered: capture.driftState.registered, refused: capture.driftState.refused, yawDegrees: capture.driftState.offsetDegrees[0], workerFailure: capture.driftState.workerFailure, description: capture.driftDescription }
                : null,
            }
          : null,
        model: app.modelInfo ? { name: app.modelInfo.name, warnings: [...app.modelInfo.warnings], animation: app.modelInfo.animation } : null,
        anchor: app.anchor ? [...app.anchor] : null,
        lighting: app.lighting,
        gpu: app.gpuState,
        groundTruth: app.hasGroundTruth,
        calibration: { origin: app.calibration.origin, message: app.calibration.message },
        radiometry: capture?.radiometryState
          ? (({ solves, images, message, lastSolve, solvesOn, workerFailure }) => ({ solves, images, message, solvesOn, workerFailure, responseSolved: lastSolve?.responseSolved ?? false, exposureSpanStops: lastSolve?.exposureSpanStops ?? 0 }))(capture.radiometryState)
          : null,
        mainThreadOpenCvCalls: openCvCalls(),
      };
    },
    on: (event, listener) => app.on(event, listener),
    player: {
      play: () => app.currentPlayer?.play(),
      pause: () => app.currentPlayer?.pause(),
      seek: async (index) => app.currentPlayer?.seek(index),
      setLoop: (on) => {
        if (app.currentPlayer) app.currentPlayer.loop = on;
      },
    },
    probeMap(probe) {
      const radiance = app.capture?.capture.probeMaps(probe)?.radiance;
      if (!radiance) return null;
      return Array.from({ length: CUBE_FACES }, (_, f) => toBase64(readFace(app.gl, radiance, f)));
    },
    buildNow: (probe) => app.capture?.capture.buildNow(probe),
    flushCpuCopies: () => app.capture?.capture.flushCpuCopies(),
    live: () => live()?.latestStatus ?? null,
    open: async (search, options = {}) => app.open(await sourceFromUrl(search, app.gpuContext), { speed: options.speed ?? 1, loop: options.loop ?? false }),
    loadModel: async (url) => (await app.loadModel(url)).warnings,
    exportLighting: async (what) => {
      const { name, bytes } = await app.exportLighting(what);
      return { name, base64: toBase64(bytes) };
    },
    memory: () => {
      const capture = app.capture?.capture;
      return {
        wasmHeapBytes: wasmHeapBytes(),
        captureBytes: capture ? capture.memoryBytes() : null,
        budgetBytes: capture ? capture.options.memoryBudgetBytes : null,
        evictions: capture ? { ...capture.evictionCounts } : null,
      };
    },
    debug: {
      recordObjectCoverage: (on) => app.recordObjectCoverage(on),
      objectCoverage: () => (app.objectCoverage ? app.objectCoverage.map((s) => ({ ...s })) : null),
      cpuCopySteps: () => app.capture?.capture.cpuCopySteps ?? 0,
      extractionSteps: () => app.capture?.capture.extractionSteps ?? 0,
    },
  };
}
