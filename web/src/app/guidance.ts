// The hint the live overlay and the replay view show: where the probe that lights the
// object (the one nearest it) lacks data, in words relative to the user's view.
import { quatRotate } from '../common/quat';
import type { Quat, Vec3 } from '../common/vec';
import type { ProbePipeline } from '../ibl/probePipeline';
import { coverageHint } from '../ui/coverageHint';

/** objectPosition: world metres; viewOrientation: the camera's worldFromCamera quaternion (x, y, z, w). */
export function objectProbeHint(pipeline: ProbePipeline, objectPosition: readonly number[] | null, viewOrientation: Quat): string {
  if (!objectPosition) return 'place the object first';
  const scheduler = pipeline.capture.scheduler;
  const near = scheduler.nearestProbes(objectPosition[0]!, objectPosition[2]!, 1)[0];
  const info = near ? scheduler.probeInfo(near.probe) : null;
  if (!info) return 'look around';
  const view: Vec3 = quatRotate(viewOrientation, [0, 0, -1]);
  const hint = coverageHint(info.imagesByCone, scheduler.coneDirections, view);
  return hint ? `${hint.text} (the object's probe has no image towards ${Math.round(100 * hint.share)}% of its cones)` : "the object's probe has images all around";
}
