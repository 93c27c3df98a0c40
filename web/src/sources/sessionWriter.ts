// Writes frames from any source to the session format (v1). Images are stored as
// given (already JPEG or PNG: no recompression) and streamed out through fflate's
// Zip to a sink as they arrive, so the writer holds no image; only the manifest
// (a few hundred bytes per frame) is kept until finish(), where it is written last.
import { Zip, ZipDeflate, ZipPassThrough } from 'fflate';
import type { Frame } from './frame';
import { sniffImageType } from './sessionReader';
import { SESSION_FORMAT, SESSION_VERSION, type SessionManifest } from './sessionSchema';

/** Receives the zip's bytes in order. */
export interface ByteSink {
  write(chunk: Uint8Array): void;
}

/** Collects everything in memory (tests, small sessions). */
export class MemorySink implements ByteSink {
  private readonly chunks: Uint8Array[] = [];
  write(chunk: Uint8Array): void {
    this.chunks.push(chunk);
  }
  bytes(): Uint8Array {
    const out = new Uint8Array(this.chunks.reduce((n, c) => n + c.length, 0));
    let at = 0;
    for (const c of this.chunks) out.set(c, at), (at += c.length);
    return out;
  }
}

export type SessionHeader = Omit<SessionManifest, 'format' | 'version' | 'frames' | 'groundTruth'> & {
  groundTruth?: Omit<NonNullable<SessionManifest['groundTruth']>, 'poses' | 'exposureSeconds'>;
};

// A fixed entry time makes the same frames give the same bytes (round-trip and hash tests).
const ENTRY_MTIME = new Date(Date.UTC(2020, 0, 1));

export class SessionWriter {
  private readonly zip: Zip;
  private readonly manifest: SessionManifest;
  private finished = false;
  private error: Error | null = null;

  constructor(
    header: SessionHeader,
    private readonly sink: ByteSink,
  ) {
    const { groundTruth, ...rest } = header;
    this.manifest = { format: SESSION_FORMAT, version: SESSION_VERSION, ...rest, frames: [] };
    if (groundTruth) this.manifest.groundTruth = { ...groundTruth, poses: [], exposureSeconds: [] };
    this.zip = new Zip((err, chunk) => {
      if (err) this.error = err;
      else this.sink.write(chunk);
    });
  }

  get frameCount(): number {
    return this.manifest.frames.length;
  }

  private addFile(path: string, bytes: Uint8Array, compress: boolean): void {
    const entry = compress ? new ZipDeflate(path, { level: 6 }) : new ZipPassThrough(path);
    entry.mtime = ENTRY_MTIME;
    this.zip.add(entry);
    entry.push(bytes, true);
    if (this.error) throw this.error;
  }

  /** Adds a frame; its image must carry its encoded bytes (JPEG or PNG). */
  addFrame(frame: Frame): void {
    if (this.finished) throw new Error('session already finished');
    const encoded = frame.image.encoded;
    if (!encoded || !sniffImageType(encoded.bytes)) throw new Error(`frame ${frame.index} has no JPEG or PNG bytes to record`);
    const n = this.manifest.frames.length;
    const path = `frames/${String(n).padStart(6, '0')}.${encoded.mimeType === 'image/png' ? 'png' : 'jpg'}`;
    this.addFile(path, encoded.bytes, false);
    const k = frame.intrinsics;
    const s = this.manifest.intrinsics;
    const sameIntrinsics = k.fx === s.fx && k.fy === s.fy && k.cx === s.cx && k.cy === s.cy && k.width === s.width && k.height === s.height;
    this.manifest.frames.push({
      t: frame.timestampSeconds,
      image: path,
      position: [...frame.worldFromCamera.position],
      orientation: [...frame.worldFromCamera.orientation],
      exposure: { ...frame.exposure },
      ...(sameIntrinsics ? {} : { intrinsics: { ...k } }),
    });
    const gt = this.manifest.groundTruth;
    if (gt) {
      if (!frame.groundTruth) throw new Error(`frame ${frame.index} has no ground truth but the session declares one`);
      gt.poses.push({ position: [...frame.groundTruth.worldFromCamera.position], orientation: [...frame.groundTruth.worldFromCamera.orientation] });
      gt.exposureSeconds.push(frame.groundTruth.exposureSeconds);
    }
  }

  addCalibrationImage(bytes: Uint8Array, exposureSeconds: number): void {
    const list = (this.manifest.calibration ??= { images: [] }).images;
    const path = `calibration/${String(list.length).padStart(3, '0')}.${sniffImageType(bytes) === 'image/png' ? 'png' : 'jpg'}`;
    this.addFile(path, bytes, false);
    list.push({ image: path, exposureSeconds });
  }

  /** Writes manifest.json and the zip's central directory. */
  finish(): SessionManifest {
    if (this.finished) throw new Error('session already finished');
    this.finished = true;
    this.addFile('manifest.json', new TextEncoder().encode(JSON.stringify(this.manifest)), true);
    this.zip.end();
    if (this.error) throw this.error;
    return this.manifest;
  }
}
