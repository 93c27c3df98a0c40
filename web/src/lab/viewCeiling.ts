// The coverage a session could give at most: the solid-angle fraction of directions that
// fall inside at least one frame's image, at the frames' true orientations. Under the
// distant-light assumption the projection makes, that is what any probe of the session
// could hold from data if every frame were kept; the eval reports it beside effective
// coverage so a coverage figure reads against what its trajectory saw (#14).
import type { Intrinsics, Pose } from '../common/camera';
import { faceSolidAngles, texelDirection } from '../common/cubeMath';
import { quatConjugate, quatRotate } from '../common/quat';

/** Direction texels per face side at which the ceiling is measured (6144 directions, 2.8 degrees apart). */
export const VIEW_CEILING_FACE = 32;

/** Whether direction d (world) lands inside the image of a camera at orientation q (looks down -Z, image y down). */
export function inView(d: readonly number[], q: readonly number[], k: Intrinsics): boolean {
  const c = quatRotate(quatConjugate(q), d);
  if (c[2] >= 0) return false;
  const x = k.cx + (k.fx * c[0]) / -c[2];
  const y = k.cy - (k.fy * c[1]) / -c[2];
  return x >= 0 && x < k.width && y >= 0 && y < k.height;
}

/** Solid-angle fraction of the sphere inside any of the poses' images (orientations only). */
export function viewCeiling(poses: readonly Pose[], k: Intrinsics, n = VIEW_CEILING_FACE): number {
  const omega = faceSolidAngles(n);
  let seen = 0;
  for (let f = 0; f < 6; f++) {
    for (let j = 0; j < n; j++) {
      for (let i = 0; i < n; i++) {
        const d = texelDirection(f, i, j, n);
        if (poses.some((p) => inView(d, p.orientation, k))) seen += omega[j * n + i]!;
      }
    }
  }
  return seen / (4 * Math.PI);
}
