// A source of frames with random access: replay and synthetic sessions implement it;
// SessionPlayer adds the clock (play, pause, seek, loop, speed).
import type { Frame, SourceCapabilities } from './frame';
import type { CameraResponse } from './sessionSchema';

export interface FrameSource {
  readonly kind: 'replay' | 'synthetic' | 'live';
  /** A short description for the UI. */
  readonly label: string;
  readonly capabilities: SourceCapabilities;
  readonly frameCount: number;
  /** The camera's inverse response if known (else capture assumes sRGB). */
  readonly cameraResponse: CameraResponse | null;
  /** Synthetic sessions: the panorama the frames were rendered from, and its radiance scale. */
  readonly groundTruthPanorama: { name: string; radianceScale: number } | null;
  timestampOf(index: number): number;
  /** The frame, decoded; the caller releases it (releaseFrame) when done. */
  frame(index: number): Promise<Frame>;
  /** Sources with GPU resources make them again after a lost WebGL context. */
  restoreGpu?(gl: WebGL2RenderingContext): void;
  dispose(): void;
}
