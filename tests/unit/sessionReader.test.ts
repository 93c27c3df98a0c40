// Session format v1 reading: the malformed corpus (each with its specific message),
// lazy decoding of a long session, and the JSON Schema export.
import fs from 'node:fs';
import path from 'node:path';
import jpeg from 'jpeg-js';
import { zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { SessionError } from '../../web/src/sources/sessionErrors';
import { type ImageDecoder, SessionReader, decodeCp437 } from '../../web/src/sources/sessionReader';
import { MAX_MESSAGE_CHARS } from '../../web/src/common/untrustedText';
import { rawZip } from '../../tools/lib/rawZip';
import { deflateRawSync } from 'node:zlib';
import { decodeWithJpegJs } from './helpers/jpegDecoder';
import { sessionJsonSchema } from '../../web/src/sources/sessionSchema';

const corpus = path.resolve(__dirname, '..', 'fixtures', 'malformed');
const expected = JSON.parse(fs.readFileSync(path.join(corpus, 'expected.json'), 'utf8')) as Array<{ file: string; code: string; message: string }>;


describe('malformed session corpus', () => {
  it('has at least 12 cases', () => expect(expected.length).toBeGreaterThanOrEqual(12));

  for (const c of expected) {
    it(`${c.file}: ${c.code}`, () => {
      const bytes = new Uint8Array(fs.readFileSync(path.join(corpus, c.file)));
      let error: unknown;
      try {
        SessionReader.fromBytes(bytes);
      } catch (e) {
        error = e;
      }
      expect(error).toBeInstanceOf(SessionError);
      expect((error as SessionError).code).toBe(c.code);
      expect((error as SessionError).message.startsWith(c.message), (error as Error).message).toBe(true);
    });
  }

  it('the valid session of the corpus reads, so the cases fail for their one defect', async () => {
    const r = SessionReader.fromBytes(new Uint8Array(fs.readFileSync(path.join(corpus, 'valid.zip'))));
    expect(r.frameCount).toBe(3);
    const f = await r.frame(2, decodeWithJpegJs);
    expect([f.image.width, f.image.height]).toEqual([8, 6]);
  });

  it('a JPEG with a broken body fails at decode time with the frame named', async () => {
    const r = SessionReader.fromBytes(new Uint8Array(fs.readFileSync(path.join(corpus, 'jpeg-body-corrupt.zip'))));
    await expect(r.frame(1, decodeWithJpegJs)).rejects.toThrow(/^frame 1 image 'frames\/000001.jpg' could not be decoded/);
    await expect(r.frame(0, decodeWithJpegJs)).resolves.toBeTruthy();
  });
});

describe('hostile zips (issue #19)', () => {
  const read = (bytes: Uint8Array) => {
    try {
      SessionReader.fromBytes(bytes);
    } catch (e) {
      return e as SessionError;
    }
    return null;
  };
  const frames = (n: number) => Array.from({ length: n }, (_, i) => ({ t: i * 0.1, image: `f${i}.jpg`, position: [0, 1.5, 0], orientation: [0, 0, 0, 1], exposure: { seconds: 0.01, iso: 100, source: 'metadata' } }));
  const manifest = (n: number) => ({
    format: 'lumicap-session', version: 1, createdBy: 'test', device: { description: 'test', capabilities: { canSetExposure: false, knowsResponse: false } },
    intrinsics: { fx: 8, fy: 8, cx: 4, cy: 3, width: 8, height: 6 }, cameraResponse: { kind: 'named', name: 'srgb' }, frames: frames(n),
  });
  const jpg = new Uint8Array(jpeg.encode({ data: new Uint8Array(8 * 6 * 4).fill(90), width: 8, height: 6 }, 80).data);
  const enc = (s: string) => new TextEncoder().encode(s);

  it('every corpus case is refused with a message of at most 400 characters', () => {
    for (const c of expected) expect(read(new Uint8Array(fs.readFileSync(path.join(corpus, c.file))))!.message.length, c.file).toBeLessThanOrEqual(MAX_MESSAGE_CHARS);
  });

  it('a real deflate bomb (64 MB of zeros in 64 KB) declared at its size is refused before inflating', () => {
    const bomb = deflateRawSync(new Uint8Array(64 * 2 ** 20));
    expect(bomb.length).toBeLessThan(100_000);
    const zip = rawZip([{ name: 'manifest.json', data: enc(JSON.stringify(manifest(1))) }, { name: 'f0.jpg', method: 8, data: bomb, declaredSize: 64 * 2 ** 20 }]);
    const e = read(zip)!;
    expect(e.code).toBe('zip-limits');
    expect(e.message).toMatch(/^zip entry 'f0.jpg' declares 64 MB, more than the 32 MB/);
  });

  it('a deflate stream that lies low about its size cannot inflate past what it declared', () => {
    const body = new Uint8Array(64 * 2 ** 20);
    body.set(jpg);
    const zip = rawZip([{ name: 'manifest.json', data: enc(JSON.stringify(manifest(1))) }, { name: 'f0.jpg', method: 8, data: deflateRawSync(body), declaredSize: 2 ** 20 }]);
    // fflate inflates into a buffer of the declared size: it stops there (or refuses).
    const e = read(zip);
    if (e) expect(e.code).toBe('truncated-zip');
    else expect(SessionReader.fromBytes(zip).encodedImage(0).bytes.length).toBeLessThanOrEqual(2 ** 20);
  });

  it('entries the manifest does not name are never inflated, however big they claim to be', () => {
    const bomb = deflateRawSync(new Uint8Array(64 * 2 ** 20));
    const zip = rawZip([{ name: 'manifest.json', data: enc(JSON.stringify(manifest(1))) }, { name: 'f0.jpg', data: jpg }, { name: 'junk.bin', method: 8, data: bomb, declaredSize: 64 * 2 ** 20 }]);
    const r = SessionReader.fromBytes(zip);
    expect(r.frameCount).toBe(1);
    expect(r.entry('junk.bin')).toBeUndefined();
  });

  it('an image named twice is refused, not taken silently', () => {
    const zip = rawZip([{ name: 'manifest.json', data: enc(JSON.stringify(manifest(1))) }, { name: 'f0.jpg', data: jpg }, { name: 'f0.jpg', data: enc('GIF89a') }]);
    expect(read(zip)!.code).toBe('duplicate-entry');
  });

  it('names without the UTF-8 flag are read as CP437, as the zip specification says', async () => {
    const r = SessionReader.fromBytes(new Uint8Array(fs.readFileSync(path.join(corpus, 'valid-cp437-names.zip'))));
    expect(r.manifest.frames[1]!.image).toBe('frames/caf\u00e9-1.jpg');
    const f = await r.frame(1, decodeWithJpegJs);
    expect(f.image.width).toBe(8);
    expect(decodeCp437(new Uint8Array([0x43, 0x82, 0xe1, 0xff]))).toBe('C\u00e9\u00df\u00a0');
  });

  it('deeply nested and huge values in the manifest give short messages, no stack overflow', () => {
    const deep = `{"format": ${'['.repeat(200_000)}${']'.repeat(200_000)}, "version": 1}`;
    const e = read(rawZip([{ name: 'manifest.json', data: enc(deep) }]))!;
    expect(['not-a-session', 'bad-json']).toContain(e.code);
    expect(e.message.length).toBeLessThanOrEqual(MAX_MESSAGE_CHARS);
    const longVersion = read(rawZip([{ name: 'manifest.json', data: enc(JSON.stringify({ format: 'lumicap-session', version: 'v'.repeat(1e6) })) }]))!;
    expect(longVersion.code).toBe('unknown-version');
    expect(longVersion.message.length).toBeLessThan(200);
  });
});

describe('streaming-friendly reading', () => {
  it('loads a 2-minute 10 fps 640x480 JPEG session without decoding any frame', async () => {
    const data = new Uint8Array(640 * 480 * 4);
    for (let i = 0; i < data.length; i++) data[i] = (i * 7) & 255;
    const jpg = new Uint8Array(jpeg.encode({ data, width: 640, height: 480 }, 85).data);
    const frames = Array.from({ length: 1200 }, (_, i) => ({
      t: i / 10, image: `frames/${i}.jpg`, position: [0, 1.5, 0], orientation: [0, 0, 0, 1], exposure: { seconds: 0, iso: 0, source: 'unknown' },
    }));
    const manifest = {
      format: 'lumicap-session', version: 1, createdBy: 'test', device: { description: 'test', capabilities: { canSetExposure: false, knowsResponse: false } },
      intrinsics: { fx: 500, fy: 500, cx: 320, cy: 240, width: 640, height: 480 }, cameraResponse: null, frames,
    };
    const files: Record<string, Uint8Array> = { 'manifest.json': new TextEncoder().encode(JSON.stringify(manifest)) };
    for (const f of frames) files[f.image] = jpg;
    const zip = zipSync(files, { level: 0 });
    let decoded = 0;
    const counting: ImageDecoder = async (b, m) => (decoded++, decodeWithJpegJs(b, m));
    const r = SessionReader.fromBytes(zip);
    expect(r.frameCount).toBe(1200);
    expect(r.durationSeconds).toBeCloseTo(119.9, 10);
    expect(decoded).toBe(0);
    // Held: the encoded bytes (~1200 x JPEG size), not 1200 x 1.2 MB of pixels.
    expect(r.encodedImage(1199).bytes.length).toBe(jpg.length);
    const f = await r.frame(600, counting);
    expect(decoded).toBe(1);
    expect(f.image.pixels!.length).toBe(640 * 480 * 4);
  });
});

describe('schema export', () => {
  it('exports a JSON Schema of the manifest for other tools', () => {
    const schema = sessionJsonSchema() as { type: string; properties: Record<string, unknown>; required: string[] };
    expect(schema.type).toBe('object');
    expect(Object.keys(schema.properties)).toEqual(expect.arrayContaining(['format', 'version', 'frames', 'intrinsics', 'groundTruth']));
    expect(schema.required).toEqual(expect.arrayContaining(['format', 'version', 'frames']));
  });
});
