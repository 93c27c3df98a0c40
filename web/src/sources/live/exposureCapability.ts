// Whether the phone's camera offers manual exposure through getUserMedia (Android
// Chrome's image-capture constraints: exposureMode 'manual', exposureTime in 100 us
// units). Probed before the AR session (the AR session owns the camera while it runs)
// and recorded in the session; cameraBracket.ts uses it for the calibration bracket.
import type { SessionManifest } from '../sessionSchema';

export type ExposureControl = NonNullable<SessionManifest['device']['exposureControl']>;

export async function probeExposureControl(timeoutMs = 4000): Promise<ExposureControl> {
  if (!navigator.mediaDevices?.getUserMedia) return { status: 'no-camera-api' };
  let stream: MediaStream | null = null;
  try {
    const request = navigator.mediaDevices.getUserMedia({ video: { facingMode: 'environment' }, audio: false });
    const timeout = new Promise<never>((_, reject) => setTimeout(() => reject(new Error(`no camera answer in ${timeoutMs} ms`)), timeoutMs));
    stream = await Promise.race([request, timeout]);
    const track = stream.getVideoTracks()[0];
    const caps = (track?.getCapabilities?.() ?? {}) as MediaTrackCapabilities & { exposureMode?: string[]; exposureTime?: { min: number; max: number; step: number } };
    if (!caps.exposureMode?.includes('manual')) return { status: 'no-manual-mode', detail: `exposure modes: ${(caps.exposureMode ?? []).join(', ') || 'none reported'}` };
    const t = caps.exposureTime;
    return t ? { status: 'manual-available', exposureTime: { min: t.min, max: t.max, step: t.step } } : { status: 'manual-available' };
  } catch (e) {
    const err = e as DOMException;
    if (err.name === 'NotAllowedError') return { status: 'denied', detail: err.message };
    return { status: 'error', detail: err.message ?? String(e) };
  } finally {
    stream?.getTracks().forEach((t) => t.stop());
  }
}
