// The frame and capture panels: what the current frame is and what the core made of it.
import type { CaptureSession } from '../capture/captureSession';
import type { FrameDecision } from '../core/captureScheduler';
import type { Frame } from '../sources/frame';
import { fillDefinitionList } from './definitionList';

const fixed = (v: readonly number[], digits: number) => v.map((x) => x.toFixed(digits)).join(', ');

export function showFrame(dl: HTMLElement, frame: Frame, count: number): void {
  fillDefinitionList(dl, [
    ['frame', `${frame.index + 1} / ${count}`],
    ['time', `${frame.timestampSeconds.toFixed(2)} s`],
    ['position', `${fixed(frame.worldFromCamera.position, 3)} m`],
    ['orientation', fixed(frame.worldFromCamera.orientation, 4)],
    ['exposure', frame.exposure.source === 'unknown' ? 'unknown' : `1/${(1 / frame.exposure.seconds).toFixed(0)} s (${frame.exposure.source})`],
  ]);
  // Exact values for automation: the same numbers as the session's manifest.
  dl.dataset.index = String(frame.index);
  dl.dataset.pose = JSON.stringify(frame.worldFromCamera);
}

/** How the capture knows exposure and response: from the source, or from the pixels. */
function radiometryText(engine: CaptureSession): string {
  const r = engine.radiometryState;
  if (!r) return engine.options.radiometry === 'none' ? 'unknown: t = 1 (radiometry off)' : 'from the source';
  const s = r.lastSolve;
  if (!s) return `from the pixels: ${r.images} images, no solve yet`;
  const failure = r.workerFailure ? `; ${r.workerFailure}` : '';
  return `from the pixels: ${s.ids.length} images, ${s.exposureSpanStops.toFixed(1)} stops, response ${s.responseSolved ? 'solved' : 'prior'}${r.message && r.message !== r.workerFailure ? ` (${r.message})` : ''}${failure}`;
}

export function showCapture(dl: HTMLElement, engine: CaptureSession, d: FrameDecision, hint: string): void {
  if (d.status !== 0) {
    fillDefinitionList(dl, [['frame rejected', d.statusText, 'bad']]);
    return;
  }
  const probeCount = engine.scheduler.probeCount();
  const probe = d.probe >= 0 ? engine.scheduler.probeInfo(d.probe) : null;
  const mem = engine.memoryBytes();
  fillDefinitionList(dl, [
    ['mode', engine.options.mode === 'hdr' ? 'HDR (thesis 4.5)' : 'SDR baseline (thesis 4.4)'],
    ['probe', `${d.probe} of ${probeCount}${d.inRadius ? '' : ` (far field: ${d.distanceMetres.toFixed(2)} m from its centre${engine.scheduler.config.farFieldFrames ? '' : ', dropped: strict radius'})`}`],
    ['cone', d.cone >= 0 ? `${d.cone}${d.keep ? ' (kept)' : ''}` : 'none'],
    ['ready cones', probe ? `${probe.readyCones} / 54` : '-'],
    ['kept images', probe ? String(probe.keptImages) : '-'],
    ['seen', probe ? `${(100 * probe.seenSolidAngleFraction).toFixed(1)}% of the sphere` : '-'],
    ['builds', probe ? `${probe.buildCount}${probe.needsBuild ? ' (build due)' : ''}` : '-'],
    ['GPU memory', `${(mem.images / 1e6).toFixed(1)} MB images, ${(mem.maps / 1e6).toFixed(1)} MB maps`],
    ['exposure', radiometryText(engine)],
    ['unseen', engine.fillDescription],
    ['pose drift', engine.driftDescription],
    ['hint', hint],
  ]);
  dl.dataset.builds = String(engine.completedBuilds.length);
}
