// Where the object stands and how big it is, one rule for the app, live AR and the eval:
//   anchor   on the floor (local-floor y = 0), 1 m ahead of a pose's horizontal view
//            direction (the first frame's, or the viewer's when AR has no hit test);
//            a hit test or the URL can give it instead;
//   size     scaled so its height is OBJECT_HEIGHT_METRES, standing on the anchor
//            (the bounding box's bottom at the anchor, centred on it horizontally),
//            unless that makes it wider than MAX_FOOTPRINT_HEIGHTS heights (a flat model:
//            a zero-height plane was scaled 350000x), then its width sets the scale;
//            a model with no extent at all keeps its own units;
//   beside   the split view's second copy: 1.5 object heights to the right of the first view.
import { quatRotate } from '../common/quat';
import type { Pose } from '../common/camera';
import type { Vec3 } from '../common/vec';
import { type Mat4, scaleTranslate } from './cameraMatrices';

/** Height of the placed object, metres. */
export const OBJECT_HEIGHT_METRES = 0.35;

export interface Bounds {
  min: readonly number[];
  max: readonly number[];
}

export interface FloorPlacement {
  anchor: Vec3;
  /** Horizontal unit vector to the right of the pose's view. */
  right: Vec3;
}

/** On the floor, `distance` metres ahead of the pose (its view direction made horizontal). */
export function floorAhead(pose: Pose, distance = 1): FloorPlacement {
  const f = quatRotate(pose.orientation, [0, 0, -1]);
  const len = Math.hypot(f[0], f[2]) || 1;
  const p = pose.position;
  return { anchor: [p[0] + (distance * f[0]) / len, 0, p[2] + (distance * f[2]) / len], right: [-f[2] / len, 0, f[0] / len] };
}

/** The widest a placed object may be, in object heights (the Lantern is 0.6, the Duck 1.2). */
export const MAX_FOOTPRINT_HEIGHTS = 4;

/** The scale that places a model of these bounds (model units to metres). */
export function placementScale(bounds: Bounds, height = OBJECT_HEIGHT_METRES): number {
  const lo = bounds.min;
  const hi = bounds.max;
  const tall = hi[1]! - lo[1]!;
  const wide = Math.max(hi[0]! - lo[0]!, hi[2]! - lo[2]!);
  const s = Math.min(tall > 0 ? height / tall : Infinity, wide > 0 ? (MAX_FOOTPRINT_HEIGHTS * height) / wide : Infinity);
  return Number.isFinite(s) && s > 0 ? s : 1;
}

/** worldFromObject: scaled by placementScale and standing on `anchor`. */
export function standingTransform(bounds: Bounds, anchor: readonly number[], height = OBJECT_HEIGHT_METRES): Mat4 {
  const lo = bounds.min;
  const hi = bounds.max;
  const s = placementScale(bounds, height);
  return scaleTranslate(s, [anchor[0]! - (s * (lo[0]! + hi[0]!)) / 2, anchor[1]! - s * lo[1]!, anchor[2]! - (s * (lo[2]! + hi[2]!)) / 2]);
}

/** The split view's anchor: 1.5 object heights to the right of the first. */
export function besideAnchor(p: FloorPlacement): Vec3 {
  const o = 1.5 * OBJECT_HEIGHT_METRES;
  return [p.anchor[0] + o * p.right[0], p.anchor[1], p.anchor[2] + o * p.right[2]];
}
