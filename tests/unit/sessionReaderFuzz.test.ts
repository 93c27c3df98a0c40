// Property-based fuzzing of the session reader (fast-check): mutations of the valid and
// malformed corpora at three levels (zip structure, manifest JSON, image headers). The
// property: reading either gives a session whose images all fit the caps, or throws a
// SessionError with a capped message; never another exception, a hang or a crash.
// npm test runs a few hundred cases with a fixed seed; `npm run fuzz` runs it for as
// long as asked (LUMICAP_FUZZ_SECONDS) and reports the number of cases.
import fs from 'node:fs';
import path from 'node:path';
import fc from 'fast-check';
import { unzipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { rawZip } from '../../tools/lib/rawZip';
import { MAX_MESSAGE_CHARS } from '../../web/src/common/untrustedText';
import { SessionError } from '../../web/src/sources/sessionErrors';
import { SessionReader, ZIP_LIMITS } from '../../web/src/sources/sessionReader';

const corpus = path.resolve(__dirname, '..', 'fixtures', 'malformed');
const seeds = fs.readdirSync(corpus).filter((f) => f.endsWith('.zip') && fs.statSync(path.join(corpus, f)).size < 200_000).sort().map((f) => new Uint8Array(fs.readFileSync(path.join(corpus, f))));
const valid = new Uint8Array(fs.readFileSync(path.join(corpus, 'valid.zip')));
const validFiles = unzipSync(valid);
const validManifest = JSON.parse(new TextDecoder().decode(validFiles['manifest.json']!)) as Record<string, unknown>;

const seconds = Number(process.env['LUMICAP_FUZZ_SECONDS'] ?? 0);
const budget = seconds > 0 ? { numRuns: Number.MAX_SAFE_INTEGER, interruptAfterTimeLimit: seconds * 1000, markInterruptAsFailure: false } : { numRuns: 300, seed: 19 };

/** The property, for any bytes. */
function readsOrRefuses(bytes: Uint8Array): void {
  let reader: SessionReader | null = null;
  try {
    reader = SessionReader.fromBytes(bytes);
  } catch (e) {
    if (!(e instanceof SessionError)) throw new Error(`not a SessionError: ${(e as Error)?.name}: ${(e as Error)?.message}`);
    if (e.message.length > MAX_MESSAGE_CHARS) throw new Error(`message of ${e.message.length} characters`);
    return;
  }
  let total = 0;
  for (let i = 0; i < reader.frameCount; i++) {
    const img = reader.encodedImage(i);
    if (img.bytes.length > ZIP_LIMITS.maxImageBytes) throw new Error('an image over the cap');
    total += img.bytes.length;
    reader.frameInfo(i);
  }
  if (total > ZIP_LIMITS.maxInflatedBytes) throw new Error('images over the session cap');
}

// Zip structure: byte edits anywhere, extreme values in header fields, truncation, splicing.
const zipMutation = fc.tuple(fc.constantFrom(...seeds), fc.array(fc.oneof(
  fc.record({ kind: fc.constant('byte' as const), at: fc.nat(), value: fc.integer({ min: 0, max: 255 }) }),
  fc.record({ kind: fc.constant('u32' as const), at: fc.nat(), value: fc.constantFrom(0, 1, 0xffff, 0x7fffffff, 0xffffffff, 0x04034b50, 0x02014b50, 0x06054b50) }),
  fc.record({ kind: fc.constant('truncate' as const), at: fc.nat(), value: fc.constant(0) }),
  fc.record({ kind: fc.constant('splice' as const), at: fc.nat(), value: fc.integer({ min: 1, max: 64 }) }),
), { minLength: 1, maxLength: 6 })).map(([seed, edits]) => {
  let b = seed.slice();
  for (const e of edits) {
    if (b.length === 0) break;
    const at = e.at % b.length;
    if (e.kind === 'byte') b[at] = e.value;
    else if (e.kind === 'u32') for (let k = 0; k < 4 && at + k < b.length; k++) b[at + k] = (e.value >>> (8 * k)) & 0xff;
    else if (e.kind === 'truncate') b = b.slice(0, at);
    else b = new Uint8Array([...b.subarray(0, at), ...b.subarray(Math.min(b.length, at + e.value))]); // cut a run out
  }
  return b;
});

// Manifest JSON: any value at any key of the valid manifest, its frames or their fields.
const manifestMutation = fc.tuple(fc.constantFrom('', 'frames', 'intrinsics', 'device', 'frame'), fc.string({ maxLength: 12 }), fc.jsonValue({ maxDepth: 4 })).map(([where, key, value]) => {
  const m = structuredClone(validManifest) as Record<string, unknown>;
  const frames = m['frames'] as Array<Record<string, unknown>>;
  const target = where === '' ? m : where === 'frame' ? frames[1]! : where === 'frames' ? { frames } : (m[where] as Record<string, unknown>);
  const keys = Object.keys(target);
  const k = key.length % 3 === 0 && keys.length ? keys[key.length % keys.length]! : key;
  if (where === 'frames') m['frames'] = Array.isArray(value) ? value : [...frames, value];
  else target[k] = value;
  const files = Object.entries(validFiles).filter(([n]) => n !== 'manifest.json').map(([name, data]) => ({ name, data }));
  return rawZip([{ name: 'manifest.json', data: new TextEncoder().encode(JSON.stringify(m)) }, ...files]);
});

// Image headers: the first bytes of one frame's JPEG replaced.
const imageMutation = fc.tuple(fc.integer({ min: 0, max: 2 }), fc.uint8Array({ minLength: 1, maxLength: 16 }), fc.nat({ max: 32 })).map(([frame, bytes, at]) => {
  const files = Object.entries(validFiles).map(([name, data]) => ({ name, data: data.slice() }));
  const img = files.find((f) => f.name === `frames/00000${frame}.jpg`)!;
  img.data.set(bytes.subarray(0, Math.max(0, img.data.length - at)), Math.min(at, img.data.length - 1));
  return rawZip(files);
});

describe('session reader under property-based fuzzing', () => {
  for (const [name, arbitrary] of [['zip structure', zipMutation], ['manifest JSON', manifestMutation], ['image headers', imageMutation]] as const) {
    it(`${name}: reads or refuses with a SessionError, never anything else`, () => {
      let runs = 0;
      fc.assert(fc.property(arbitrary, (bytes) => {
        runs++;
        readsOrRefuses(bytes);
      }), budget);
      console.log(`fuzz session-reader/${name}: ${runs} cases`);
      expect(runs).toBeGreaterThan(0);
    }, Math.max(60_000, seconds * 1000 + 60_000));
  }
});
