// The view the lab's model renders use (modelRenders.ts), for them and for tests that
// make their own reference of it (e2e/gltf-transmission.spec.ts): the model stands on
// the origin, seen from 1 m at eye height 0.175 m looking down -Z, 500 px focal length.
export interface ModelView {
  /** Image side, pixels. */
  size: number;
  /** Radiance x exposure = linear pixel value (the camera's exposure, seconds). */
  exposureSeconds: number;
}

export const DEFAULT_MODEL_VIEW: ModelView = { size: 256, exposureSeconds: 0.25 };

export const POSE = { position: [0, 0.175, 1] as [number, number, number], orientation: [0, 0, 0, 1] as [number, number, number, number] };
export const FOCAL_PX = 500;
