// Reads a session file (format v1, see session-format-v1.md): a zip holding
// manifest.json and the frame images. Reading validates everything up front and
// keeps the images encoded; a frame is decoded only when asked for, so a 2-minute
// 640x480 session holds ~50 MB of JPEG bytes, not 1.4 GB of pixels.
// fflate does the zip work: small, fast, well kept, and the same code in the
// browser and in Node.
import { unzipSync } from 'fflate';
import type { Intrinsics, Pose } from '../common/camera';
import type { Exposure, Frame, FrameGroundTruth, FrameImage } from './frame';
import { SessionError } from './sessionErrors';
import { type FrameEntry, MAX_FRAMES, MAX_IMAGE_SIDE, SESSION_FORMAT, SESSION_VERSION, type SessionManifest, manifestSchema } from './sessionSchema';

const UNIT_QUATERNION_TOLERANCE = 1e-3;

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
    throw new SessionError('not-a-session', `manifest.json is not a lumicap session (format is ${JSON.stringify(obj['format'])}, expected "${SESSION_FORMAT}")`);
  }
  if (obj['version'] !== SESSION_VERSION) {
    throw new SessionError('unknown-version', `session format version ${JSON.stringify(obj['version'])} is not supported (this build reads version ${SESSION_VERSION})`);
  }
  const frames = obj['frames'];
  if (Array.isArray(frames) && frames.length > MAX_FRAMES) {
    throw new SessionError('too-many-frames', `the session declares ${frames.length} frames; at most ${MAX_FRAMES} are supported`);
  }
  const parsed = manifestSchema.safeParse(json);
  if (!parsed.success) {
    const issue = parsed.error.issues[0]!;
    const at = issue.path.length ? issue.path.map((p) => (typeof p === 'number' ? `[${p}]` : `.${String(p)}`)).join('').replace(/^\./, '') : '(top level)';
    throw new SessionError('schema', `manifest.json does not match the session schema at ${at}: ${issue.message}`);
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

export class SessionReader {
  private constructor(
    readonly manifest: SessionManifest,
    private readonly files: Record<string, Uint8Array>,
  ) {}

  /** Parses and validates a whole session; throws SessionError with a specific message. */
  static fromBytes(bytes: Uint8Array): SessionReader {
    if (bytes.length < 4 || bytes[0] !== 0x50 || bytes[1] !== 0x4b) {
      throw new SessionError('not-zip', 'this file is not a zip archive: a lumicap session is a .zip with manifest.json and images');
    }
    let files: Record<string, Uint8Array>;
    try {
      files = unzipSync(bytes);
    } catch (e) {
      throw new SessionError('truncated-zip', `the zip is truncated or corrupted (${(e as Error).message}): was the download or copy complete?`);
    }
    const manifest = parseManifest(files);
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
