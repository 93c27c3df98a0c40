// Records a live AR session in the session format (v1) straight to storage: frames the
// core keeps plus a low-rate context stream, downscaled (at most 640 px wide) and JPEG-
// encoded, streamed through SessionWriter (fflate's Zip) into a file in the origin-
// private file system (OPFS). Nothing accumulates in memory but the manifest and the
// few chunks on their way to disk (pendingBytes, its high-water mark kept for tests).
import type { Intrinsics } from '../../common/camera';
import type { CameraReadback } from '../../gpu/cameraReadback';
import { encodeWithBrowser } from '../browserImageCodec';
import type { Frame } from '../frame';
import type { SessionManifest } from '../sessionSchema';
import { type ByteSink, type SessionHeader, SessionWriter } from '../sessionWriter';

export const RECORD_MAX_WIDTH = 640;
/** Context frames between kept ones, so a replay shows the whole walk. */
export const CONTEXT_INTERVAL_SECONDS = 1;

/** Where the recording goes: an OPFS file (the app) or anything with the same methods (tests). */
export interface RecordingFile {
  write(chunk: Uint8Array): Promise<void>;
  close(): Promise<void>;
  /** The finished file (for the download). */
  blob(): Promise<Blob>;
}

export async function opfsRecordingFile(name: string): Promise<RecordingFile> {
  if (!navigator.storage?.getDirectory) throw new Error('this browser has no origin-private file system (OPFS) to record to');
  const dir = await navigator.storage.getDirectory();
  const handle = await dir.getFileHandle(name, { create: true });
  const writable = await handle.createWritable();
  return {
    write: (chunk) => writable.write(chunk as BufferSource),
    close: () => writable.close(),
    blob: () => handle.getFile(),
  };
}

/** Queues the zip's chunks to an async file in order; counts what is still in memory. */
class QueuedSink implements ByteSink {
  pendingBytes = 0;
  maxPendingBytes = 0;
  writtenBytes = 0;
  private chain: Promise<void> = Promise.resolve();
  private failure: Error | null = null;

  constructor(private readonly file: RecordingFile) {}

  write(chunk: Uint8Array): void {
    if (this.failure) throw this.failure;
    this.pendingBytes += chunk.length;
    this.maxPendingBytes = Math.max(this.maxPendingBytes, this.pendingBytes);
    this.chain = this.chain.then(async () => {
      try {
        await this.file.write(chunk);
        this.writtenBytes += chunk.length;
      } catch (e) {
        this.failure = new Error(`recording could not be written: ${(e as Error).message}`);
      } finally {
        this.pendingBytes -= chunk.length;
      }
    });
  }

  async flush(): Promise<void> {
    await this.chain;
    if (this.failure) throw this.failure;
  }
}

export interface RecorderStats {
  frames: number;
  writtenBytes: number;
  pendingBytes: number;
  maxPendingBytes: number;
  /** Frames still being encoded (bounded: when too many are in flight, context frames are skipped). */
  encoding: number;
}

const MAX_IN_FLIGHT = 8;

// Storage: a write that fails for lack of space errors the OPFS stream, and its
// uncommitted file is lost. So the recorder finishes the file while there is room:
// free space is checked every STORAGE_CHECK_SECONDS of frame time, and below the
// reserve (the manifest and central directory still to write, about 400 bytes a frame,
// plus what is in flight and the stream's swap copy) no frame is added and the
// session asks to finish.
export const STORAGE_CHECK_SECONDS = 2;
export const STORAGE_RESERVE_BYTES = 16 * 2 ** 20;
const TAIL_BYTES_PER_FRAME = 400;

/** Bytes the origin may still store (navigator.storage.estimate), null when unknown. */
export async function browserFreeStorageBytes(): Promise<number | null> {
  const e = await navigator.storage?.estimate?.();
  return e?.quota !== undefined && e.usage !== undefined ? e.quota - e.usage : null;
}

export class LiveRecorder {
  private readonly sink: QueuedSink;
  private writer: SessionWriter | null = null;
  private order: Promise<void> = Promise.resolve();
  private lastContext = -Infinity;
  private inFlight = 0;
  private frames = 0;
  private failure: Error | null = null;
  private lastStorageCheck = -Infinity;
  /** Set when free storage fell below the reserve: the recording takes no more frames. */
  storageFull: { freeBytes: number } | null = null;

  constructor(
    private readonly file: RecordingFile,
    private readonly header: (intrinsics: Intrinsics) => SessionHeader,
    /** Replaced after a lost WebGL context (LiveArSession). */
    public readback: CameraReadback,
    private readonly storage: { freeBytes: () => Promise<number | null>; full: (freeBytes: number) => void } = { freeBytes: browserFreeStorageBytes, full: () => {} },
  ) {
    this.sink = new QueuedSink(file);
  }

  get stats(): RecorderStats {
    return { frames: this.frames, writtenBytes: this.sink.writtenBytes, pendingBytes: this.sink.pendingBytes, maxPendingBytes: this.sink.maxPendingBytes, encoding: this.inFlight };
  }

  /**
   * Offers a live frame (its image a GPU texture, valid now only): recorded when the core
   * kept it, or as context every CONTEXT_INTERVAL_SECONDS. The pixels are read now; the
   * JPEG encoding and the write happen later, in frame order.
   */
  offer(frame: Frame, kept: boolean): void {
    if (this.failure) throw this.failure;
    if (this.storageFull) return;
    const t = frame.timestampSeconds;
    if (t - this.lastStorageCheck >= STORAGE_CHECK_SECONDS) {
      this.lastStorageCheck = t;
      void this.storage.freeBytes().then((free) => {
        if (free === null || this.storageFull || free >= STORAGE_RESERVE_BYTES + TAIL_BYTES_PER_FRAME * (this.frames + MAX_IN_FLIGHT)) return;
        this.storageFull = { freeBytes: free };
        this.storage.full(free);
      });
    }
    const context = t - this.lastContext >= CONTEXT_INTERVAL_SECONDS;
    if (!kept && !context) return;
    if (!kept && this.inFlight >= MAX_IN_FLIGHT) return; // the encoder is behind: skip context
    if (context) this.lastContext = t;
    const texture = frame.image.texture;
    const src = texture
      ? this.readback.read(texture, frame.image.width, frame.image.height, RECORD_MAX_WIDTH)
      : frame.image.pixels
        ? { pixels: frame.image.pixels, width: frame.image.width, height: frame.image.height }
        : null;
    if (!src) throw new Error(`frame ${frame.index} has no image to record`);
    const s = src.width / frame.image.width;
    const k = frame.intrinsics;
    const intrinsics = { fx: k.fx * s, fy: k.fy * s, cx: k.cx * s, cy: k.cy * s, width: src.width, height: src.height };
    const copy: Frame = { ...frame, intrinsics, image: { width: src.width, height: src.height } };
    this.inFlight++;
    const encoded = encodeWithBrowser(src.pixels, src.width, src.height, 'image/jpeg', 0.9);
    this.order = this.order.then(async () => {
      try {
        const bytes = await encoded;
        this.writer ??= new SessionWriter(this.header(intrinsics), this.sink);
        this.writer.addFrame({ ...copy, image: { ...copy.image, encoded: { bytes, mimeType: 'image/jpeg' } } });
        this.frames++;
      } catch (e) {
        this.failure = e as Error;
      } finally {
        this.inFlight--;
      }
    });
  }

  /** Finishes the zip (manifest last) and closes the file; returns the manifest and the file. */
  async stop(): Promise<{ manifest: SessionManifest; blob: Blob }> {
    await this.order;
    if (this.failure) throw this.failure;
    if (!this.writer) throw new Error('nothing was recorded (no frame reached the recorder)');
    const manifest = this.writer.finish();
    await this.sink.flush();
    await this.file.close();
    return { manifest, blob: await this.file.blob() };
  }
}
