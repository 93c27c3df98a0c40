// Where frames come from. Every source describes itself the same way (SourceInfo): the
// capture session is made from that, whatever the source. Recorded and rendered sessions
// (replay, synthetic) also give random access to their frames (FrameSource), and
// SessionPlayer adds the clock; live AR pushes its frames as the XR session delivers
// them (sources/live/xrCamera.ts).
import type { GpuContext } from '../gpu/gpuContext';
import type { CalibrationBracket, Frame, SourceCapabilities } from './frame';
import type { CameraResponse } from './sessionSchema';

export interface SourceInfo {
  readonly kind: 'replay' | 'synthetic' | 'live';
  /** A short description for the UI. */
  readonly label: string;
  readonly capabilities: SourceCapabilities;
  /** The camera's inverse response if known (else capture assumes sRGB). */
  readonly cameraResponse: CameraResponse | null;
  /** Synthetic sessions: the panorama the frames were rendered from, and its radiance scale. */
  readonly groundTruthPanorama: { name: string; radianceScale: number } | null;
}

export interface FrameSource extends SourceInfo {
  readonly kind: 'replay' | 'synthetic';
  readonly frameCount: number;
  timestampOf(index: number): number;
  /** The largest image width or height any frame has (pixels): it must fit the GPU's texture limit. */
  readonly largestImageSide: number;
  /** The frame, decoded; the caller releases it (releaseFrame) when done. */
  frame(index: number): Promise<Frame>;
  /** The camera's calibration bracket, when the source has one (a session's `calibration`, a synthetic camera). */
  calibrationBracket?(): Promise<CalibrationBracket | null>;
  /** Sources with GPU resources make them again after a lost WebGL context. */
  restoreGpu?(gpu: GpuContext): void;
  dispose(): void;
}

