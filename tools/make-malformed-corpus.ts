// Writes the corpus of malformed sessions (tests/fixtures/malformed/*.zip) and the
// message each must produce (expected.json). Each starts from the same valid 3-frame
// session of tiny JPEGs and breaks one thing. Run: npx tsx tools/make-malformed-corpus.ts
import fs from 'node:fs';
import path from 'node:path';
import { zipSync } from 'fflate';
import jpeg from 'jpeg-js';
import { type RawEntry, rawZip } from './lib/rawZip';

const out = path.resolve(import.meta.dirname, '..', 'tests', 'fixtures', 'malformed');
const W = 8;
const H = 6;

function tinyJpeg(shade: number): Uint8Array {
  const data = new Uint8Array(W * H * 4).fill(shade);
  return new Uint8Array(jpeg.encode({ data, width: W, height: H }, 80).data);
}

type Manifest = Record<string, unknown> & { frames: Array<Record<string, unknown>> };

function validManifest(frames = 3): Manifest {
  return {
    format: 'lumicap-session',
    version: 1,
    createdBy: 'make-malformed-corpus',
    device: { description: 'test', capabilities: { canSetExposure: false, knowsResponse: false } },
    intrinsics: { fx: 8, fy: 8, cx: 4, cy: 3, width: W, height: H },
    cameraResponse: { kind: 'named', name: 'srgb' },
    frames: Array.from({ length: frames }, (_, i) => ({
      t: i * 0.1,
      image: `frames/${String(i).padStart(6, '0')}.jpg`,
      position: [0, 1.5, 0],
      orientation: [0, 0, 0, 1],
      exposure: { seconds: 0.01, iso: 100, source: 'metadata' },
    })),
  };
}

function session(manifest: Manifest | string | null, images: Record<string, Uint8Array> = {}): Uint8Array {
  const files: Record<string, Uint8Array | [Uint8Array, { level: 9 }]> = {};
  for (let i = 0; i < 3; i++) files[`frames/${String(i).padStart(6, '0')}.jpg`] = tinyJpeg(40 + 60 * i);
  Object.assign(files, images);
  if (manifest !== null) files['manifest.json'] = [new TextEncoder().encode(typeof manifest === 'string' ? manifest : JSON.stringify(manifest)), { level: 9 }];
  return zipSync(files, { level: 0 });
}

function edit(f: (m: Manifest) => void): Manifest {
  const m = validManifest();
  f(m);
  return m;
}

const valid = session(validManifest());
const enc = (s: string) => new TextEncoder().encode(s);

// Hostile zips (issue #19), written byte by byte: what a zip tool would never make.
const MIB = 2 ** 20;
function hostile(manifest: Manifest, images: RawEntry[], extra: RawEntry[] = []): Uint8Array {
  return rawZip([{ name: 'manifest.json', data: enc(JSON.stringify(manifest)) }, ...images, ...extra]);
}
// Overlapping entries: n central records named in the manifest, all pointing at one
// 8 KB local entry, each declaring `declared` bytes.
function overlapping(n: number, declared: number): Uint8Array {
  const m = validManifest(n);
  const body = new Uint8Array(8192).fill(7);
  body.set(tinyJpeg(90));
  return hostile(m, m.frames.map((f, i) => (i === 0 ? { name: f['image'] as string, data: body, declaredSize: declared } : { name: f['image'] as string, data: body, declaredSize: declared, sharesLocalOf: 1 })));
}
function withImages(m: Manifest): RawEntry[] {
  return m.frames.map((f, i) => ({ name: f['image'] as string, data: tinyJpeg(40 + 60 * i) }));
}
const twoManifests = (() => {
  const m = validManifest();
  return rawZip([{ name: 'manifest.json', data: enc(JSON.stringify({ ...m, createdBy: 'second' })) }, ...withImages(m), { name: 'manifest.json', data: enc(JSON.stringify(m)) }]);
})();
const cases: Array<{ name: string; bytes: Uint8Array; code: string; message: string }> = [
  { name: 'not-a-zip', bytes: new TextEncoder().encode('this is a text file, not a zip'), code: 'not-zip', message: 'this file is not a zip archive' },
  { name: 'truncated-zip', bytes: valid.slice(0, valid.length - 40), code: 'truncated-zip', message: 'the zip is truncated or corrupted' },
  { name: 'missing-manifest', bytes: session(null), code: 'missing-manifest', message: 'the zip has no manifest.json' },
  { name: 'manifest-not-json', bytes: session('{"format": "lumicap-session", '), code: 'bad-json', message: 'manifest.json is not valid JSON' },
  { name: 'unknown-version', bytes: session(edit((m) => (m['version'] = 7))), code: 'unknown-version', message: 'session format version 7 is not supported (this build reads version 1)' },
  { name: 'schema-violation', bytes: session(edit((m) => (m.frames[1]!['exposure'] = { seconds: 0.01, iso: 100, source: 'guessed' }))), code: 'schema', message: 'manifest.json does not match the session schema at frames[1].exposure.source' },
  { name: 'frame-image-missing', bytes: session(edit((m) => (m.frames[2]!['image'] = 'frames/999999.jpg'))), code: 'missing-image', message: "frame 2 image 'frames/999999.jpg' is missing from the zip" },
  { name: 'image-not-decodable', bytes: session(validManifest(), { 'frames/000001.jpg': new TextEncoder().encode('GIF89a not really an image') }), code: 'bad-image', message: "frame 1 image 'frames/000001.jpg' is not a JPEG or PNG file" },
  { name: 'non-unit-quaternion', bytes: session(edit((m) => (m.frames[1]!['orientation'] = [0, 0, 0, 2]))), code: 'bad-pose', message: 'frame 1 orientation [0, 0, 0, 2] is not a finite unit quaternion' },
  { name: 'nan-quaternion', bytes: session(JSON.stringify(validManifest()).replace('"orientation":[0,0,0,1]', '"orientation":[1e999,0,0,1]')), code: 'bad-pose', message: 'frame 0 orientation [Infinity, 0, 0, 1] is not a finite unit quaternion' },
  { name: 'timestamps-out-of-order', bytes: session(edit((m) => (m.frames[2]!['t'] = 0.05))), code: 'timestamps-out-of-order', message: "frame 2 timestamp 0.05 s is earlier than frame 1's 0.1 s" },
  { name: 'zero-focal-length', bytes: session(edit((m) => ((m['intrinsics'] as Record<string, number>)['fx'] = 0))), code: 'bad-intrinsics', message: 'session intrinsics are not a plausible camera: focal length must be positive' },
  { name: 'absurd-image-width', bytes: session(edit((m) => ((m['intrinsics'] as Record<string, number>)['width'] = 100000))), code: 'bad-intrinsics', message: 'session intrinsics are not a plausible camera: image size 100000x6 is outside 1..16384 pixels' },
  { name: 'negative-exposure', bytes: session(edit((m) => ((m.frames[1]!['exposure'] as Record<string, number>)['seconds'] = -0.01))), code: 'bad-exposure', message: 'frame 1 exposure (-0.01 s, ISO 100) is negative or not finite' },
  { name: '50000-frames-3-present', bytes: session(validManifest(50000)), code: 'frame-count-mismatch', message: 'the manifest lists 50000 frames but only 3 of their images are in the zip' },
  { name: 'not-a-lumicap-manifest', bytes: session('{"format": "something-else", "version": 1}'), code: 'not-a-session', message: 'manifest.json is not a lumicap session' },
  { name: 'overlapping-entries-1gib-each', bytes: overlapping(6, 1024 * MIB), code: 'zip-limits', message: "zip entry 'frames/000000.jpg' declares 1024 MB, more than the 32 MB an entry may hold" },
  { name: 'records-sharing-one-entry', bytes: overlapping(20, 30 * MIB), code: 'zip-limits', message: 'the manifest and the images it names would inflate to more than 512 MB' },
  { name: 'duplicate-manifest', bytes: twoManifests, code: 'duplicate-entry', message: "the zip holds two entries named 'manifest.json'" },
  { name: 'timestamp-gap', bytes: session(edit((m) => (m.frames[2]!['t'] = 1e6))), code: 'timestamp-gap', message: 'frame 2 comes 999999.9 s after frame 1' },
  { name: 'panorama-path', bytes: session(edit((m) => (m['groundTruth'] = { panorama: { name: '../../x.hdr', sha256: '0'.repeat(64) }, radianceScale: 1, response: 'srgb', poses: m.frames.map(() => ({ position: [0, 1.5, 0], orientation: [0, 0, 0, 1] })), exposureSeconds: [0.01, 0.01, 0.01] }))), code: 'schema', message: 'manifest.json does not match the session schema at groundTruth.panorama.name' },
  { name: 'format-50mb', bytes: session(`{"format": "${'x'.repeat(50 * MIB)}", "version": 1}`), code: 'not-a-session', message: 'manifest.json is not a lumicap session (format is "xxxx' },
];

// Decodes in the browser only: a JPEG whose header is fine but whose body is garbage.
const brokenBody = tinyJpeg(128);
for (let i = 200; i < brokenBody.length - 2; i++) brokenBody[i] = 0xff;
fs.mkdirSync(out, { recursive: true });
for (const c of cases) fs.writeFileSync(path.join(out, `${c.name}.zip`), c.bytes);
fs.writeFileSync(path.join(out, 'jpeg-body-corrupt.zip'), session(validManifest(), { 'frames/000001.jpg': brokenBody.slice(0, 160) }));
fs.writeFileSync(path.join(out, 'valid.zip'), valid);
// Reads, but its images (12000 pixels wide, by its intrinsics) exceed any phone's and
// SwiftShader's texture limit (8192): refused when opened, before the current source stops.
fs.writeFileSync(path.join(out, 'images-beyond-gpu-limit.zip'), session(edit((m) => Object.assign(m['intrinsics'] as Record<string, number>, { width: 12000, cx: 6000 }))));
// Reads, but its ground-truth panorama is not on the server: no split view, and a message says so.
fs.writeFileSync(path.join(out, 'ground-truth-not-fetched.zip'), session(edit((m) => (m['groundTruth'] = { panorama: { name: 'not_fetched_1k.hdr', sha256: '0'.repeat(64) }, radianceScale: 1, response: 'srgb', poses: m.frames.map(() => ({ position: [0, 1.5, 0], orientation: [0, 0, 0, 1] })), exposureSeconds: [0.01, 0.01, 0.01] }))));
// Valid, but its image names are CP437 without the UTF-8 flag (old zip tools): read as CP437.
{
  const m = edit((mm) => mm.frames.forEach((f, i) => (f['image'] = `frames/caf\u00e9-${i}.jpg`)));
  const cp437 = (name: string) => new Uint8Array([...name].map((c) => (c === '\u00e9' ? 0x82 : c.charCodeAt(0))));
  fs.writeFileSync(path.join(out, 'valid-cp437-names.zip'), hostile(m, m.frames.map((f, i) => ({ name: cp437(f['image'] as string), utf8Flag: false, data: tinyJpeg(40 + 60 * i) }))));
}
fs.writeFileSync(path.join(out, 'expected.json'), `${JSON.stringify(cases.map(({ name, code, message }) => ({ file: `${name}.zip`, code, message })), null, 2)}\n`);
console.log(`wrote ${cases.length} malformed sessions, a decode-time one and a valid one to ${out}`);
