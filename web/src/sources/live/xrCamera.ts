// Live AR as a frame source (WebXR immersive-ar with raw camera access): for an XR
// frame's view that has a camera, the camera image as an opaque texture (valid only
// inside the XR frame callback), the view's pose, intrinsics from its projection matrix,
// and exposure 'unknown' (WebXR gives none). The frames go into the same capture as a
// replay's (the app's ProbePipeline); the image store copies the texture when the core
// keeps the frame.
import type { Frame } from '../frame';
import type { SourceInfo } from '../frameSource';
import { intrinsicsFromProjection } from './cameraIntrinsics';

// Raw camera access (not in @types/webxr yet).
export interface XRCamera {
  readonly width: number;
  readonly height: number;
}
export type XRViewWithCamera = XRView & { camera?: XRCamera | null };
interface CameraBinding {
  getCameraImage(camera: XRCamera): WebGLTexture;
}

/** A phone's camera through WebXR: no exposure, no response (sRGB assumed until estimated). */
export const LIVE_SOURCE: SourceInfo = {
  kind: 'live',
  label: 'live AR camera',
  capabilities: { canSetExposure: false, knowsResponse: false },
  cameraResponse: null,
  groundTruthPanorama: null,
};

export class XrCamera {
  private binding: CameraBinding | null;
  private frameIndex = 0;

  constructor(
    private readonly session: XRSession,
    gl: WebGL2RenderingContext,
  ) {
    this.binding = XrCamera.bind(session, gl);
  }

  /** The session's WebGL binding if it offers raw camera access (getCameraImage), else null. */
  private static bind(session: XRSession, gl: WebGL2RenderingContext): CameraBinding | null {
    const Binding = (globalThis as unknown as { XRWebGLBinding?: new (s: XRSession, gl: WebGL2RenderingContext) => Partial<CameraBinding> }).XRWebGLBinding;
    const b = Binding ? new Binding(session, gl) : null;
    return b && typeof b.getCameraImage === 'function' ? (b as CameraBinding) : null;
  }

  /** After a lost context: a binding on the restored context. */
  rebind(gl: WebGL2RenderingContext): void {
    this.binding = XrCamera.bind(this.session, gl);
  }

  get hasCameraAccess(): boolean {
    return this.binding !== null;
  }

  /**
   * The frame of the first view with a camera (a phone has one view; a headset's second
   * camera would only repeat the same moment from 6 cm away), or null.
   */
  frame(timeMs: number, views: readonly XRView[]): Frame | null {
    if (!this.binding) return null;
    for (const view of views as readonly XRViewWithCamera[]) {
      const camera = view.camera;
      if (!camera) continue;
      const texture = this.binding.getCameraImage(camera);
      if (!texture) return null;
      const t = view.transform;
      return {
        index: this.frameIndex++,
        timestampSeconds: timeMs / 1000,
        worldFromCamera: { position: [t.position.x, t.position.y, t.position.z], orientation: [t.orientation.x, t.orientation.y, t.orientation.z, t.orientation.w] },
        intrinsics: intrinsicsFromProjection(view.projectionMatrix, camera.width, camera.height),
        exposure: { seconds: 0, iso: 0, source: 'unknown' },
        image: { width: camera.width, height: camera.height, texture },
      };
    }
    return null;
  }
}
