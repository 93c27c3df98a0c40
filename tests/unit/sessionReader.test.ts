// Session format v1 reading: the malformed corpus (each with its specific message),
// lazy decoding of a long session, and the JSON Schema export.
import fs from 'node:fs';
import path from 'node:path';
import jpeg from 'jpeg-js';
import { zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { SessionError } from '../../web/src/sources/sessionErrors';
import { type ImageDecoder, SessionReader } from '../../web/src/sources/sessionReader';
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
