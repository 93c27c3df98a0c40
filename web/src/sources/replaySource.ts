// Replays a recorded session (desktop Chrome, no phone): frames come from the
// session file, decoded one at a time.
import { pixelsWithBrowser } from './browserImageCodec';
import type { CalibrationBracket, Frame, SourceCapabilities } from './frame';
import type { FrameSource } from './frameSource';
import { SessionError } from './sessionErrors';
import { type ImageDecoder, SessionReader, sniffImageType } from './sessionReader';

export class ReplaySource implements FrameSource {
  readonly kind = 'replay';
  readonly capabilities: SourceCapabilities;

  constructor(
    readonly reader: SessionReader,
    private readonly decode: ImageDecoder,
    readonly label: string,
  ) {
    const c = reader.manifest.device.capabilities;
    // A replay cannot take new exposures, whatever the recording device could.
    this.capabilities = { canSetExposure: false, knowsResponse: c.knowsResponse || reader.manifest.cameraResponse !== null };
  }

  static async fromUrl(url: string, decode: ImageDecoder): Promise<ReplaySource> {
    let response: Response;
    try {
      response = await fetch(url);
    } catch (e) {
      throw new SessionError('fetch-failed', `could not fetch the session ${url}: ${(e as Error).message}`);
    }
    if (!response.ok) throw new SessionError('fetch-failed', `could not fetch the session ${url}: HTTP ${response.status}`);
    const bytes = new Uint8Array(await response.arrayBuffer());
    return new ReplaySource(await SessionReader.fromBytesInWorker(bytes), decode, url.slice(url.lastIndexOf('/') + 1));
  }

  static async fromFile(file: Blob & { name?: string }, decode: ImageDecoder): Promise<ReplaySource> {
    const bytes = new Uint8Array(await file.arrayBuffer());
    return new ReplaySource(await SessionReader.fromBytesInWorker(bytes), decode, file.name ?? 'session.zip');
  }

  get frameCount(): number {
    return this.reader.frameCount;
  }

  get largestImageSide(): number {
    const m = this.reader.manifest;
    let side = Math.max(m.intrinsics.width, m.intrinsics.height);
    for (const f of m.frames) if (f.intrinsics) side = Math.max(side, f.intrinsics.width, f.intrinsics.height);
    return side;
  }

  get cameraResponse() {
    return this.reader.manifest.cameraResponse;
  }

  get groundTruthPanorama() {
    const gt = this.reader.manifest.groundTruth;
    return gt ? { name: gt.panorama.name, radianceScale: gt.radianceScale } : null;
  }

  timestampOf(index: number): number {
    return this.reader.manifest.frames[index]!.t;
  }

  frame(index: number): Promise<Frame> {
    return this.reader.frame(index, this.decode);
  }

  /** The session's calibration bracket (manifest `calibration`), decoded; null when it has none. */
  async calibrationBracket(): Promise<CalibrationBracket | null> {
    const list = this.reader.manifest.calibration?.images ?? [];
    if (list.length === 0) return null;
    const decoded = [];
    for (const c of list) {
      const bytes = this.reader.entry(c.image)!;
      const mime = sniffImageType(bytes);
      if (!mime) throw new SessionError('bad-image', `calibration image '${c.image}' is not a JPEG or PNG file`);
      try {
        decoded.push(await pixelsWithBrowser(bytes, mime));
      } catch (e) {
        throw new SessionError('bad-image', `calibration image '${c.image}' could not be decoded: ${(e as Error).message || String(e)}`);
      }
    }
    const { width, height } = decoded[0]!;
    if (decoded.some((d) => d.width !== width || d.height !== height)) throw new SessionError('bad-image', 'the calibration images differ in size');
    return { images: decoded.map((d) => d.rgba), seconds: list.map((c) => c.exposureSeconds), width, height };
  }

  dispose(): void {}
}
