// The frame model shared by every source (live WebXR, replay, synthetic).
// Conventions (WebXR local-floor): metres, right-handed, Y up; the camera looks down
// its -Z, +Y up in the image; orientation quaternions are (x, y, z, w). The camera
// model (Pose, Intrinsics) is common/camera.ts.
import type { Intrinsics, Pose } from '../common/camera';

export type ExposureSourceKind = 'metadata' | 'requested' | 'unknown';

export interface Exposure {
  /** Exposure time; 0 when unknown. */
  seconds: number;
  /** 0 when unknown. */
  iso: number;
  source: ExposureSourceKind;
}

/** The image of a frame: decoded pixels and/or a GPU texture, as the source has them. */
export interface FrameImage {
  width: number;
  height: number;
  /** Decoded image (replay, live copy). Owned by the frame: close() it when done. */
  bitmap?: ImageBitmap;
  /** RGBA8, row 0 at the top (synthetic CPU path, Node tests). */
  pixels?: Uint8Array;
  /** The encoded bytes as recorded (JPEG or PNG), when the source has them. */
  encoded?: { bytes: Uint8Array; mimeType: 'image/jpeg' | 'image/png' };
  /**
   * A GPU texture in the capture's WebGL context (live AR: XRWebGLBinding.getCameraImage),
   * valid only while the frame is being handled; rows bottom-up (GL's convention).
   */
  texture?: WebGLTexture;
}

export interface FrameGroundTruth {
  worldFromCamera: Pose;
  exposureSeconds: number;
}

export interface Frame {
  index: number;
  timestampSeconds: number;
  /** The pose the tracker reported (with drift and noise in a synthetic session). */
  worldFromCamera: Pose;
  intrinsics: Intrinsics;
  exposure: Exposure;
  image: FrameImage;
  /** Synthetic sessions only. */
  groundTruth?: FrameGroundTruth;
}

export interface SourceCapabilities {
  /** The source can take frames at a requested exposure (bracket). */
  canSetExposure: boolean;
  /** The camera's response curve is known (from the session or calibration). */
  knowsResponse: boolean;
}

/**
 * A calibration bracket (thesis 3.3.1, 4.2): three or more exposures of one still view,
 * from which the camera's response is calibrated (Debevec and Malik through the core).
 */
export interface CalibrationBracket {
  /** RGBA8, row 0 at the top, one per exposure. */
  images: Uint8Array[];
  seconds: number[];
  width: number;
  height: number;
}

/**
 * The bracket's exposures in stops around the metered one: seven, one stop apart. The
 * thesis's three (EV -2, 0, +2) left a room-and-window view with no radiances between
 * its dark and clipped codes, and so no top to the curve (st_fagans_interior: 0.31..0.36
 * log RMSE of f^-1 per channel, 0.008..0.026 with seven; measured with the core's
 * calibration on the eval's first views).
 */
export const CALIBRATION_BRACKET_EV = [-3, -2, -1, 0, 1, 2, 3] as const;

/** Releases what a frame holds (its decoded bitmap). */
export function releaseFrame(frame: Frame): void {
  frame.image.bitmap?.close();
}
