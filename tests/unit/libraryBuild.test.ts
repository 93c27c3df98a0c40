// The library as a user installs it (build/lib, made by npm run build / npm test's build):
// the package's entries resolve, load in plain Node ES modules (three.js the user's own
// copy), carry their type declarations, and the bundled export code writes files an
// independent reader (three.js's HDRLoader, ktx-parse) reads back.
import fs from 'node:fs';
import path from 'node:path';
import { read as readKtx2 } from 'ktx-parse';
import { FloatType } from 'three';
import { HDRLoader } from 'three/examples/jsm/loaders/HDRLoader.js';
import { describe, expect, it } from 'vitest';
import type { ProbeSnapshot } from '../../web/src/export/probeSnapshot';

const lib = path.resolve(import.meta.dirname, '..', '..', 'build', 'lib');

function snapshot(n: number): ProbeSnapshot {
  const faces = Array.from({ length: 6 }, (_, f) => Float32Array.from({ length: n * n * 4 }, (_, k) => (k % 4 === 3 ? 1 : 0.25 * (f + 1))));
  const specular = [n, n / 2, n / 4].map((size) => ({ size, faces: Array.from({ length: 6 }, () => new Float32Array(size * size * 4).fill(0.5)) }));
  return { probe: 3, centreMetres: [1, 0, 2], builds: 2, faceSize: n, radiance: faces, specular, specularRoughness: [0.1, 0.3, 0.6], seenFraction: 1, meanCoverage: 1, exposure: { scale: 'measured', lastFrameSeconds: 0.01 } };
}

describe('the library build', () => {
  it('has the package entries and their type declarations', () => {
    const pkg = JSON.parse(fs.readFileSync(path.join(lib, 'package.json'), 'utf8'));
    expect(pkg.name).toBe('lumicap');
    expect(pkg.peerDependencies.three).toBeTruthy();
    for (const entry of Object.values(pkg.exports) as Array<{ import: string; types: string }>) {
      expect(fs.existsSync(path.join(lib, entry.import)), entry.import).toBe(true);
      expect(fs.existsSync(path.join(lib, entry.types)), entry.types).toBe(true);
    }
    // The wasm core ships as a file beside the code, not inlined.
    expect(fs.readdirSync(path.join(lib, 'assets')).some((f) => f.endsWith('.wasm'))).toBe(true);
  });

  it("loads as ES modules and its bundled exporters write readable files", async () => {
    const m = await import(path.join(lib, 'lumicap.js'));
    const three = await import(path.join(lib, 'lumicap-three.js'));
    expect(typeof m.Lumicap).toBe('function');
    expect(typeof three.LumicapEnvironment).toBe('function');
    expect(m.EXPORT_FORMATS).toEqual(['hdr', 'exr', 'ktx2']);
    const files: Array<{ name: string; bytes: Uint8Array }> = await m.probeFiles(snapshot(8));
    expect(files.map((f) => f.name)).toEqual(['probe-3.hdr', 'probe-3.exr', 'probe-3.ktx2', 'probe-3.json']);
    const hdr = files[0]!.bytes;
    const loader = new HDRLoader();
    loader.setDataType(FloatType);
    const img = loader.parse(hdr.buffer.slice(hdr.byteOffset, hdr.byteOffset + hdr.byteLength) as ArrayBuffer) as unknown as { width: number; height: number };
    expect([img.width, img.height]).toEqual([32, 16]);
    const ktx = readKtx2(files[2]!.bytes);
    // The mirror, then the specular mips of 4 and 2 texels: a chain of three levels.
    expect([ktx.faceCount, ktx.levelCount, ktx.pixelWidth]).toEqual([6, 3, 8]);
    const sidecar = JSON.parse(new TextDecoder().decode(files[3]!.bytes));
    expect(sidecar.ktx2.roughnessPerLevel).toEqual([0, 0.3, 0.6]);
    expect(sidecar.exposureScale).toBe('measured');
  });
});
