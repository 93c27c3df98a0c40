// The thesis's calibration bracket on a phone (3.3.1, 4.2), taken before the AR session
// (which then owns the camera): the environment camera through getUserMedia, frames in
// manual exposure at CALIBRATION_BRACKET_EV around what auto-exposure chose, each after
// the camera settled. Chrome for Android offers exposureMode 'manual' and exposureTime (in
// units of 100 us, per the Image Capture spec) on most ARCore phones; elsewhere this says
// why it cannot, and capture uses its prior instead.
import { CALIBRATION_BRACKET_EV, type CalibrationBracket } from '../frame';

type ExposureCaps = MediaTrackCapabilities & { exposureMode?: string[]; exposureTime?: { min: number; max: number; step: number } };
type ExposureSettings = MediaTrackSettings & { exposureTime?: number; exposureMode?: string };

export interface CapturedBracket {
  bracket: CalibrationBracket;
}

/** Milliseconds a new exposure time takes to reach the frames (a few frames at 30 fps). */
const SETTLE_MS = 400;

async function grabPixels(video: HTMLVideoElement, width: number, height: number): Promise<Uint8Array> {
  await new Promise((r) => setTimeout(r, SETTLE_MS));
  const canvas = new OffscreenCanvas(width, height);
  const ctx = canvas.getContext('2d');
  if (!ctx) throw new Error('no 2D canvas to read camera frames with');
  ctx.drawImage(video, 0, 0, width, height);
  return new Uint8Array(ctx.getImageData(0, 0, width, height).data.buffer);
}

/** Takes the bracket, or says why not (no camera API, no manual exposure, denied...). */
export async function captureCameraBracket(): Promise<CapturedBracket | { error: string }> {
  if (!navigator.mediaDevices?.getUserMedia) return { error: 'this browser has no camera API (getUserMedia)' };
  let stream: MediaStream | null = null;
  try {
    stream = await navigator.mediaDevices.getUserMedia({ video: { facingMode: 'environment', width: { ideal: 640 }, height: { ideal: 480 } }, audio: false });
    const track = stream.getVideoTracks()[0];
    if (!track) return { error: 'the camera gave no video track' };
    const caps = (track.getCapabilities?.() ?? {}) as ExposureCaps;
    if (!caps.exposureMode?.includes('manual') || !caps.exposureTime) return { error: `this camera offers no manual exposure (exposure modes: ${(caps.exposureMode ?? []).join(', ') || 'none reported'})` };
    const video = document.createElement('video');
    video.muted = true;
    video.playsInline = true;
    video.srcObject = stream;
    await video.play();
    const width = video.videoWidth;
    const height = video.videoHeight;
    if (!width || !height) return { error: 'the camera gave frames of no size' };
    const settings = track.getSettings() as ExposureSettings;
    const range = caps.exposureTime;
    const metered = settings.exposureTime && settings.exposureTime > 0 ? settings.exposureTime : Math.sqrt(range.min * range.max);
    const images: Uint8Array[] = [];
    const seconds: number[] = [];
    for (const ev of CALIBRATION_BRACKET_EV) {
      const t = Math.min(range.max, Math.max(range.min, metered * 2 ** ev));
      await track.applyConstraints({ advanced: [{ exposureMode: 'manual', exposureTime: t } as MediaTrackConstraintSet] });
      images.push(await grabPixels(video, width, height));
      seconds.push(((track.getSettings() as ExposureSettings).exposureTime ?? t) * 1e-4);
    }
    await track.applyConstraints({ advanced: [{ exposureMode: 'continuous' } as MediaTrackConstraintSet] }).catch(() => {});
    return { bracket: { images, seconds, width, height } };
  } catch (e) {
    const err = e as DOMException;
    if (err.name === 'NotAllowedError') return { error: `camera permission denied (${err.message})` };
    return { error: err.message || String(e) };
  } finally {
    stream?.getTracks().forEach((t) => t.stop());
  }
}
