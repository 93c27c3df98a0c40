// A replayed session's probes kept across a page reload (localStore.ts, store 'captures'):
// open the same session again and the object is lit by what was captured before, while
// playback shows the frames already captured without capturing them twice.
// Key: the session's manifest (SHA-256 of its JSON: every frame's time, pose and image
// name) and the capture options (all of them shape the maps). Maps are kept as
// half floats (the GPU's RGBA16F, bit for bit): 0.79 MB per probe at 128 px.
// Record format version CAPTURE_RECORD_VERSION; a record of another version is refused
// with a message and deleted (a capture is cheap to make again, unlike a calibration).
import { halvesToFloats, toHalves } from '../common/half';
import type { CaptureOptions } from '../capture/captureOptions';
import type { PersistedCapture } from '../capture/captureSession';
import type { FrameSource } from '../sources/frameSource';
import { ReplaySource } from '../sources/replaySource';
import { deleteRecord, getRecord, putRecord } from './localStore';

export const CAPTURE_RECORD_VERSION = 1;

export interface StoredCapture {
  key: string;
  version: number;
  savedAt: string;
  sessionLabel: string;
  /** The last frame the capture took (time and index): later frames are captured on. */
  lastCapturedSeconds: number;
  lastCapturedIndex: number;
  mode: 'hdr' | 'sdr';
  faceSize: number;
  core: Uint8Array;
  frameExposure: number;
  /** Per built probe: its six faces' RGBA halves, one after another. */
  maps: Array<{ probe: number; builds: number; halves: Uint16Array }>;
}

/**
 * The key of a source's capture under these options, or null for sources that are not
 * kept (synthetic: made again in a moment; live: never the same twice).
 */
export async function captureKey(source: FrameSource, options: CaptureOptions): Promise<string | null> {
  if (!(source instanceof ReplaySource) || !globalThis.crypto?.subtle) return null;
  const hex = async (text: string) => [...new Uint8Array(await crypto.subtle.digest('SHA-256', new TextEncoder().encode(text)))].map((b) => b.toString(16).padStart(2, '0')).join('');
  // Every option shapes the maps (method, face size, fill, budget, ...): a capture kept
  // under other options is another capture.
  const sortedOptions = JSON.stringify(options, (_k, v: unknown) => (v && typeof v === 'object' && !Array.isArray(v) ? Object.fromEntries(Object.entries(v).sort(([a], [b]) => a.localeCompare(b))) : v));
  return `${await hex(JSON.stringify(source.reader.manifest))} ${(await hex(sortedOptions)).slice(0, 16)}`;
}

export interface KeptCapture {
  capture: PersistedCapture;
  lastCapturedSeconds: number;
  lastCapturedIndex: number;
  savedAt: string;
}

/** The kept capture for a key, null when none; throws (after deleting it) on a record of another version. */
export async function loadCapture(key: string): Promise<KeptCapture | null> {
  const r = await getRecord<StoredCapture>('captures', key);
  if (!r) return null;
  if (r.version !== CAPTURE_RECORD_VERSION) {
    await deleteRecord('captures', key).catch(() => undefined);
    throw new Error(`the probes kept from an earlier visit have record version ${r.version}, this app reads ${CAPTURE_RECORD_VERSION}; they were dropped and the session is captured again`);
  }
  const n = r.faceSize * r.faceSize * 4;
  const maps = r.maps.map((m) => ({ probe: m.probe, builds: m.builds, faces: Array.from({ length: 6 }, (_, f) => halvesToFloats(m.halves.subarray(f * n, (f + 1) * n), new Float32Array(n))) }));
  return { capture: { mode: r.mode, faceSize: r.faceSize, core: r.core, maps, frameExposure: r.frameExposure, copies: 0 }, lastCapturedSeconds: r.lastCapturedSeconds, lastCapturedIndex: r.lastCapturedIndex, savedAt: r.savedAt };
}

export async function saveCapture(key: string, sessionLabel: string, c: PersistedCapture, lastCapturedSeconds: number, lastCapturedIndex: number): Promise<void> {
  const maps = c.maps.map((m) => {
    const halves = new Uint16Array(6 * m.faces[0]!.length);
    m.faces.forEach((f, i) => halves.set(toHalves(f), i * f.length));
    return { probe: m.probe, builds: m.builds, halves };
  });
  const record: StoredCapture = { key, version: CAPTURE_RECORD_VERSION, savedAt: new Date().toISOString(), sessionLabel, lastCapturedSeconds, lastCapturedIndex, mode: c.mode, faceSize: c.faceSize, core: c.core, frameExposure: c.frameExposure, maps };
  await putRecord('captures', record);
}
