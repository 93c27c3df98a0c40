// glTF through the wasm core's embind API under Node, with files from the fetched assets.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { describe, expect, it } from 'vitest';
import { externalUris, loadGltfAsset } from '../../web/src/render/gltfAsset';
import { loadNodeCore } from './nodeCore';

const models = path.join(process.env['LUMICAP_CACHE'] ?? path.join(os.homedir(), '.cache', 'lumicap'), 'assets', 'models');
const fromDisk = async (url: string) => new Uint8Array(fs.readFileSync(new URL(url)));

describe('glTF loading through the wasm core', () => {
  it('loads Lantern (.gltf + .bin + PNGs) with its counts and material', async () => {
    const { module } = await loadNodeCore();
    const s = await loadGltfAsset(module, path.join(models, 'Lantern/glTF/Lantern.gltf'), fromDisk);
    expect(s.primitives).toHaveLength(3);
    expect(s.primitives.reduce((n, p) => n + p.positions.length / 3, 0)).toBe(4145);
    expect(s.primitives.reduce((n, p) => n + p.indices.length, 0)).toBe(16182);
    expect(s.materials[0]!.name).toBe('LanternPost_Mat');
    expect(s.images.map((i) => i.mimeType)).toEqual(['image/png', 'image/png', 'image/png', 'image/png']);
    expect(s.images[0]!.bytes.subarray(1, 4)).toEqual(new Uint8Array([0x50, 0x4e, 0x47])); // encoded PNG bytes, not pixels
  });

  it('loads the Duck .glb', async () => {
    const { module } = await loadNodeCore();
    const s = await loadGltfAsset(module, path.join(models, 'KhronosSampleModels/Duck/glTF_Binary/Duck.glb'), fromDisk);
    expect(s.primitives[0]!.indices.length).toBe(12636);
    expect(s.materials[0]!.metallicFactor).toBe(0);
  });

  it('gives a specific error for a broken file and lists external URIs', async () => {
    const { module } = await loadNodeCore();
    await expect(loadGltfAsset(module, 'broken.gltf', async () => new TextEncoder().encode('{"asset": {"version": "2.0"}, "buffers": [{"uri": "x.bin", "byteLength": 8}]}'))).rejects.toThrow(/^broken.gltf: /);
    expect(externalUris({ buffers: [{ uri: 'a.bin' }, { uri: 'data:application/octet-stream;base64,AA==' }], images: [{ uri: 'b.png' }, { uri: 'a.bin' }] })).toEqual(['a.bin', 'b.png']);
  });
});
