// Reads a session file (format v1, see session-format-v1.md): a zip holding
// manifest.json and the frame images. Reading validates everything up front and
// keeps the images encoded; a frame is decoded only when asked for, so a 2-minute
// 640x480 session holds ~50 MB of JPEG bytes, not 1.4 GB of pixels.
// fflate does the zip work: small, fast, well kept, and the same code in the
// browser and in Node. Only manifest.json and the images it names are inflated, in
// two passes, and only within caps on declared sizes and entry count checked before
// anything is inflated: a 1 MB zip of overlapping entries must not become 6 GB.
import { type UnzipFileInfo, unzipSync } from 'fflate';
import type { Intrinsics, Pose } from '../common/camera';
import { clipText, describeValue } from '../common/untrustedText';
import type { Exposure, Frame, FrameGroundTruth, FrameImage } from './frame';
import { runWorkerTask } from '../common/workerTask';
import { SessionError, type SessionErrorCode } from './sessionErrors';
import { type FrameEntry, MAX_FRAMES, MAX_IMAGE_SIDE, SESSION_FORMAT, SESSION_VERSION, type SessionManifest, manifestSchema } from './sessionSchema';

const UNIT_QUATERNION_TOLERANCE = 1e-3;

// Caps for a phone browser. A 2-minute 640x480 session is about 50 MB of JPEG and a
// 1 MB manifest; MAX_FRAMES (200,000) entries of about 300 bytes fit the manifest cap.
export const ZIP_LIMITS = {
  maxEntries: MAX_FRAMES + 1000,
  maxManifestBytes: 96 * 2 ** 20,
  maxImageBytes: 32 * 2 ** 20,
  maxInflatedBytes: 512 * 2 ** 20,
} as const;
// A longer pause between frames is not a recording: replay would wait for it.
export const MAX_FRAME_GAP_SECONDS = 60;

const MIB = 2 ** 20;
const fmtMib = (bytes: number) => `${(bytes / MIB).toFixed(bytes < 10 * MIB ? 1 : 0)} MB`;

// IBM code page 437, bytes 0x80-0xFF: the ZIP specification's encoding for names
// whose entry lacks the UTF-8 flag (general purpose bit 11). fflate would read them
// as Latin-1.
const CP437_HIGH = 'ÇüéâäàåçêëèïîìÄÅÉæÆôöòûùÿÖÜ¢£¥₧ƒáíóúñÑªº¿⌐¬½¼¡«»░▒▓│┤╡╢╖╕╣║╗╝╜╛┐└┴┬├─┼╞╟╚╔╩╦╠═╬╧╨╤╥╙╘╒╓╫╪┘┌█▄▌▐▀αßΓπΣσµτΦΘΩδ∞φε∩≡±≥≤⌠⌡÷≈°∙·√ⁿ²■\u00a0';
export function decodeCp437(bytes: Uint8Array): string {
  let out = '';
  for (const b of bytes) out += b < 0x80 ? String.fromCharCode(b) : CP437_HIGH[b - 0x80]!;
  return out;
}

const quoteName = (name: string) => `'${clipText(name, 80)}'`;

/** Inflates the entries `want` accepts; refuses duplicates, too many entries and sizes over the caps. */
function inflate(bytes: Uint8Array, want: (f: UnzipFileInfo) => boolean): Record<string, Uint8Array> {
  const names = new Set<string>();
  let total = 0;
  try {
    return unzipSync(bytes, {
      filenameDecoder: decodeCp437,
      filter: (f) => {
        if (names.size >= ZIP_LIMITS.maxEntries) throw new SessionError('zip-limits', `the zip has more than ${ZIP_LIMITS.maxEntries} entries`);
        if (names.has(f.name)) throw new SessionError('duplicate-entry', `the zip holds two entries named ${quoteName(f.name)}: which one is meant is ambiguous`);
        names.add(f.name);
        if (!want(f)) return false;
        // Stored entries copy `size` bytes; deflated ones inflate into `originalSize`.
        const declared = Math.max(f.size, f.originalSize);
        const cap = f.name === 'manifest.json' ? ZIP_LIMITS.maxManifestBytes : ZIP_LIMITS.maxImageBytes;
        if (declared > cap) throw new SessionError('zip-limits', `zip entry ${quoteName(f.name)} declares ${fmtMib(declared)}, more than the ${fmtMib(cap)} an entry may hold`);
        total += declared;
        if (total > ZIP_LIMITS.maxInflatedBytes) throw new SessionError('zip-limits', `the manifest and the images it names would inflate to more than ${fmtMib(ZIP_LIMITS.maxInflatedBytes)}, the most a session may hold in a browser`);
        return true;
      },
    });
  } catch (e) {
    if (e instanceof SessionError) throw e;
    throw new SessionError('truncated-zip', `the zip is truncated or corrupted (${clipText((e as Error).message, 120)}): was the download or copy complete?`);
  }
}

export type ImageMimeType = 'image/jpeg' | 'image/png';

/** Decodes encoded image bytes; the browser's uses createImageBitmap. */
export type ImageDecoder = (bytes: Uint8Array, mimeType: ImageMimeType) => Promise<FrameImage>;

export function sniffImageType(bytes: Uint8Array): ImageMimeType | null {
  if (bytes.length >= 3 && bytes[0] === 0xff && bytes[1] === 0xd8 && bytes[2] === 0xff) return 'image/jpeg';
  const png = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
  if (bytes.length >= 8 && png.every((b, i) => bytes[i] === b)) return 'image/png';
  return null;
}

function checkIntrinsics(k: Intrinsics, where: string): void {
  const bad = (why: string) => new SessionError('bad-intrinsics', `${where} intrinsics are not a plausible camera: ${why}`);
  for (const name of ['fx', 'fy', 'cx', 'cy'] as const) if (!Number.isFinite(k[name])) throw bad(`${name} is not finite`);
  if (k.fx <= 0 || k.fy <= 0) throw bad(`focal length must be positive (fx ${k.fx}, fy ${k.fy})`);
  if (k.width < 1 || k.height < 1 || k.width > MAX_IMAGE_SIDE || k.height > MAX_IMAGE_SIDE) {
    throw bad(`image size ${k.width}x${k.height} is outside 1..${MAX_IMAGE_SIDE} pixels`);
  }
  if (k.cx < 0 || k.cx > k.width || k.cy < 0 || k.cy > k.height) throw bad(`principal point (${k.cx}, ${k.cy}) is outside the image`);
}

function checkPose(position: readonly number[], orientation: readonly number[], where: string): void {
  if (!position.every(Number.isFinite)) throw new SessionError('bad-pose', `${where} position [${position.join(', ')}] is not finite`);
  const n = Math.hypot(...orientation);
  if (!orientation.every(Number.isFinite) || Math.abs(n - 1) > UNIT_QUATERNION_TOLERANCE) {
    throw new SessionError('bad-pose', `${where} orientation [${orientation.join(', ')}] is not a finite unit quaternion (|q| = ${n})`);
  }
}

function parseManifest(files: Record<string, Uint8Array>): SessionManifest {
  const raw = files['manifest.json'];
  if (!raw) throw new SessionError('missing-manifest', 'the zip has no manifest.json at its top level: not a lumicap session');
  let json: unknown;
  try {
    json = JSON.parse(new TextDecoder().decode(raw));
  } catch (e) {
    throw new SessionError('bad-json', `manifest.json is not valid JSON: ${(e as Error).message}`);
  }
  const obj = (json ?? {}) as Record<string, unknown>;
  if (obj['format'] !== SESSION_FORMAT) {
    throw new SessionError('not-a-session', `manifest.json is not a lumicap session (format is ${describeValue(obj['format'])}, expected "${SESSION_FORMAT}")`);
  }
  if (obj['version'] !== SESSION_VERSION) {
    throw new SessionError('unknown-version', `session format version ${describeValue(obj['version'])} is not supported (this build reads version ${SESSION_VERSION})`);
  }
  const frames = obj['frames'];
  if (Array.isArray(frames) && frames.length > MAX_FRAMES) {
    throw new SessionError('too-many-frames', `the session declares ${frames.length} frames; at most ${MAX_FRAMES} are supported`);
  }
  const parsed = manifestSchema.safeParse(json);
  if (!parsed.success) {
    const issue = parsed.error.issues[0]!;
    const at = issue.path.length ? issue.path.map((p) => (typeof p === 'number' ? `[${p}]` : `.${clipText(String(p), 40)}`)).join('').replace(/^\./, '') : '(top level)';
    throw new SessionError('schema', `manifest.json does not match the session schema at ${clipText(at, 120)}: ${clipText(issue.message, 160)}`);
  }
  return parsed.data;
}

function checkSemantics(m: SessionManifest, files: Record<string, Uint8Array>): void {
  checkIntrinsics(m.intrinsics, 'session');
  let previous = -Infinity;
  m.frames.forEach((f, i) => {
    if (f.intrinsics) checkIntrinsics(f.intrinsics, `frame ${i}`);
    if (!Number.isFinite(f.t)) throw new SessionError('timestamps-out-of-order', `frame ${i} timestamp is not a finite number`);
    if (f.t < previous) {
      throw new SessionError('timestamps-out-of-order', `frame ${i} timestamp ${f.t} s is earlier than frame ${i - 1}'s ${previous} s: frames must be in time order`);
    }
    if (i > 0 && f.t - previous > MAX_FRAME_GAP_SECONDS) {
      throw new SessionError('timestamp-gap', `frame ${i} comes ${f.t - previous} s after frame ${i - 1}: more than the ${MAX_FRAME_GAP_SECONDS} s pause a recording may have (replay would wait for it)`);
    }
    previous = f.t;
    checkPose(f.position, f.orientation, `frame ${i}`);
    const e = f.exposure;
    if (!Number.isFinite(e.seconds) || e.seconds < 0 || !Number.isFinite(e.iso) || e.iso < 0) {
      throw new SessionError('bad-exposure', `frame ${i} exposure (${e.seconds} s, ISO ${e.iso}) is negative or not finite`);
    }
    if (e.source !== 'unknown' && e.seconds === 0) throw new SessionError('bad-exposure', `frame ${i} exposure source is '${e.source}' but its time is 0`);
  });
  const gt = m.groundTruth;
  if (gt) {
    if (gt.poses.length !== m.frames.length || gt.exposureSeconds.length !== m.frames.length) {
      throw new SessionError('bad-ground-truth', `ground truth has ${gt.poses.length} poses and ${gt.exposureSeconds.length} exposures for ${m.frames.length} frames`);
    }
    gt.poses.forEach((p, i) => checkPose(p.position, p.orientation, `ground-truth pose ${i}`));
  }
  const missing = m.frames.filter((f) => !files[f.image]);
  if (missing.length > 1) {
    throw new SessionError('frame-count-mismatch', `the manifest lists ${m.frames.length} frames but only ${m.frames.length - missing.length} of their images are in the zip (first missing: ${missing[0]!.image})`);
  }
  if (missing.length === 1) {
    const i = m.frames.indexOf(missing[0]!);
    throw new SessionError('missing-image', `frame ${i} image '${missing[0]!.image}' is missing from the zip`);
  }
  for (const c of m.calibration?.images ?? []) {
    if (!files[c.image]) throw new SessionError('missing-image', `calibration image '${c.image}' is missing from the zip`);
  }
  m.frames.forEach((f, i) => {
    if (!sniffImageType(files[f.image]!)) throw new SessionError('bad-image', `frame ${i} image '${f.image}' is not a JPEG or PNG file`);
  });
}

/** The session worker's answer (sessionParse.worker.ts). */
export type SessionParseReply = { ok: true; manifest: SessionManifest; files: Record<string, Uint8Array> } | { ok: false; code: SessionErrorCode; message: string };

export class SessionReader {
  private constructor(
    readonly manifest: SessionManifest,
    private readonly files: Record<string, Uint8Array>,
  ) {}

  /**
   * fromBytes in a worker (the browser): a large or hostile file does not freeze the
   * page. `bytes`' buffer is transferred to the worker (unusable here afterwards).
   */
  static async fromBytesInWorker(bytes: Uint8Array): Promise<SessionReader> {
    const buffer = bytes.byteOffset === 0 && bytes.byteLength === bytes.buffer.byteLength ? (bytes.buffer as ArrayBuffer) : bytes.slice().buffer;
    let reply: SessionParseReply;
    try {
      reply = await runWorkerTask<{ bytes: ArrayBuffer }, SessionParseReply>(() => new Worker(new URL('./sessionParse.worker.ts', import.meta.url), { type: 'module', name: 'lumicap session reader' }), { bytes: buffer }, [buffer], 'the session could not be read');
    } catch (e) {
      throw new SessionError('worker-failed', (e as Error).message);
    }
    if (!reply.ok) throw new SessionError(reply.code, reply.message);
    return new SessionReader(reply.manifest, reply.files);
  }

  /** The entries read: the manifest's images (the worker sends them back). */
  get entries(): Record<string, Uint8Array> {
    return this.files;
  }

  /** Parses and validates a whole session; throws SessionError with a specific message. */
  static fromBytes(bytes: Uint8Array): SessionReader {
    if (bytes.length < 4 || bytes[0] !== 0x50 || bytes[1] !== 0x4b) {
      throw new SessionError('not-zip', 'this file is not a zip archive: a lumicap session is a .zip with manifest.json and images');
    }
    // Pass 1: the listing (duplicates, entry count) and manifest.json alone.
    const manifest = parseManifest(inflate(bytes, (f) => f.name === 'manifest.json'));
    // Pass 2: the images the manifest names, nothing else.
    const named = new Set([...manifest.frames.map((f) => f.image), ...(manifest.calibration?.images ?? []).map((c) => c.image)]);
    const files = inflate(bytes, (f) => named.has(f.name));
    checkSemantics(manifest, files);
    return new SessionReader(manifest, files);
  }

  get frameCount(): number {
    return this.manifest.frames.length;
  }

  get durationSeconds(): number {
    const f = this.manifest.frames;
    return f.length ? f[f.length - 1]!.t - f[0]!.t : 0;
  }

  entry(path: string): Uint8Array | undefined {
    return this.files[path];
  }

  /** Everything about frame i except its pixels. */
  frameInfo(i: number): Omit<Frame, 'image'> {
    const f: FrameEntry | undefined = this.manifest.frames[i];
    if (!f) throw new RangeError(`frame ${i} is outside 0..${this.frameCount - 1}`);
    const pose: Pose = { position: [...f.position], orientation: [...f.orientation] };
    const exposure: Exposure = { ...f.exposure };
    const out: Omit<Frame, 'image'> = { index: i, timestampSeconds: f.t, worldFromCamera: pose, intrinsics: { ...(f.intrinsics ?? this.manifest.intrinsics) }, exposure };
    const gt = this.manifest.groundTruth;
    if (gt) {
      const p = gt.poses[i]!;
      const truth: FrameGroundTruth = { worldFromCamera: { position: [...p.position], orientation: [...p.orientation] }, exposureSeconds: gt.exposureSeconds[i]! };
      out.groundTruth = truth;
    }
    return out;
  }

  encodedImage(i: number): { bytes: Uint8Array; mimeType: ImageMimeType } {
    const path = this.manifest.frames[i]!.image;
    const bytes = this.files[path]!;
    return { bytes, mimeType: sniffImageType(bytes)! };
  }

  /** Decodes frame i; a broken image gives SessionError('bad-image'). */
  async frame(i: number, decode: ImageDecoder): Promise<Frame> {
    const info = this.frameInfo(i);
    const encoded = this.encodedImage(i);
    let image: FrameImage;
    try {
      image = await decode(encoded.bytes, encoded.mimeType);
    } catch (e) {
      throw new SessionError('bad-image', `frame ${i} image '${this.manifest.frames[i]!.image}' could not be decoded: ${(e as Error).message || String(e)}`);
    }
    if (image.width !== info.intrinsics.width || image.height !== info.intrinsics.height) {
      image.bitmap?.close();
      throw new SessionError('bad-image', `frame ${i} image is ${image.width}x${image.height} but its intrinsics say ${info.intrinsics.width}x${info.intrinsics.height}`);
    }
    image.encoded = encoded;
    return { ...info, image };
  }
}
