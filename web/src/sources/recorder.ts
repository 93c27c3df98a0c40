// Records any source's frames to the session format. The live path (a later issue)
// feeds frames as they come; this records a whole random-access source.
import { encodeWithBrowser } from './browserImageCodec';
import { releaseFrame } from './frame';
import type { FrameSource } from './frameSource';
import { ReplaySource } from './replaySource';
import type { SessionManifest } from './sessionSchema';
import { type ByteSink, type SessionHeader, SessionWriter } from './sessionWriter';
import { SyntheticSource } from './synthetic/syntheticSource';
import { syntheticHeader } from './synthetic/syntheticSession';

export const RECORDER_NAME = 'lumicap recorder 0.1';

export function headerOf(source: FrameSource): SessionHeader {
  if (source instanceof SyntheticSource) return syntheticHeader(source.config, source.panoramaSha256, `${RECORDER_NAME} (synthetic GPU source)`);
  if (source instanceof ReplaySource) {
    const { format: _f, version: _v, frames: _frames, calibration: _c, groundTruth, ...rest } = source.reader.manifest;
    const header: SessionHeader = { ...rest };
    if (groundTruth) {
      const { poses: _p, exposureSeconds: _e, ...gt } = groundTruth;
      header.groundTruth = gt;
    }
    return header;
  }
  throw new Error(`cannot make a session header for a ${source.kind} source`);
}

/**
 * The calibration bracket goes with the session: a replay's as recorded (the encoded bytes
 * copied), a synthetic phone camera's rendered and stored as PNG (lossless).
 */
async function addCalibration(source: FrameSource, writer: SessionWriter): Promise<void> {
  if (source instanceof ReplaySource) {
    for (const c of source.reader.manifest.calibration?.images ?? []) writer.addCalibrationImage(source.reader.entry(c.image)!, c.exposureSeconds);
  } else if (source instanceof SyntheticSource && source.cameraResponse === null) {
    const b = source.renderCalibrationBracket();
    for (let k = 0; k < b.images.length; k++) writer.addCalibrationImage(await encodeWithBrowser(b.images[k]!, b.width, b.height, 'image/png', 1), b.seconds[k]!);
  }
}

export async function recordSession(source: FrameSource, sink: ByteSink, onProgress?: (done: number, total: number) => void): Promise<SessionManifest> {
  const writer = new SessionWriter(headerOf(source), sink);
  await addCalibration(source, writer);
  for (let i = 0; i < source.frameCount; i++) {
    const frame = await source.frame(i);
    try {
      writer.addFrame(frame);
    } finally {
      releaseFrame(frame);
    }
    onProgress?.(i + 1, source.frameCount);
  }
  return writer.finish();
}
