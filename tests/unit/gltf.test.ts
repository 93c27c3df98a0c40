// glTF through the wasm core's embind API under Node, with files from the fetched assets.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { describe, expect, it } from 'vitest';
import { externalUris, loadGltfAsset } from '../../web/src/render/gltfAsset';
import { MAX_FOOTPRINT_HEIGHTS, OBJECT_HEIGHT_METRES, placementScale } from '../../web/src/render/placement';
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

describe('the embind glTF API carries the new fields', () => {
  it('gives the texture transform, sampler, second UV set and materials to JS as the core read them', async () => {
    const { module } = await loadNodeCore();
    const tt = await loadGltfAsset(module, path.join(models, 'KhronosSampleModels/TextureTransformTest/glTF/TextureTransformTest.gltf'), fromDisk);
    const scale = tt.materials.find((m) => m.name === 'Scale')!.baseColorTexture;
    expect(scale.uvFromTexcoord).toEqual([1.5, -0, 0, 0, 1.5, 0, 0, 0, 1]);
    expect([scale.wrapS, scale.wrapT, scale.minFilter, scale.magFilter]).toEqual([33071, 33071, 9729, 9729]);
    const multi = await loadGltfAsset(module, path.join(models, 'MultiUVTest/glTF/MultiUVTest.gltf'), fromDisk);
    expect(multi.materials[0]!.emissiveTexture.texCoord).toBe(1);
    expect(multi.primitives[0]!.texcoords1.length).toBe(multi.primitives[0]!.texcoords.length);
    const unlit = await loadGltfAsset(module, path.join(models, 'KhronosSampleModels/UnlitTest/glTF/UnlitTest.gltf'), fromDisk);
    expect(unlit.materials.every((m) => m.unlit)).toBe(true);
    expect(unlit.primitives.every((p) => p.colors.length === 0 && p.texcoords1.length === 0)).toBe(true);
  });
});

describe('placement scale', () => {
  it('keeps the height rule for ordinary models and gives flat or degenerate ones a sane size', () => {
    // The Lantern: 25.6 units tall, 15.3 wide: 0.35 m tall.
    expect(placementScale({ min: [-7.6, 0, -2], max: [7.7, 25.6, 2] }) * 25.6).toBeCloseTo(0.35, 6);
    // A plane with no height (the 350000x case): as wide as MAX_FOOTPRINT_HEIGHTS heights.
    const flat = placementScale({ min: [-1, 0, -1], max: [1, 0, 1] });
    expect(flat * 2).toBeCloseTo(MAX_FOOTPRINT_HEIGHTS * OBJECT_HEIGHT_METRES, 6);
    // Nearly flat: the width rule wins too, not the 1e6-times height rule.
    expect(placementScale({ min: [-1, 0, -1], max: [1, 1e-6, 1] }) * 2).toBeCloseTo(MAX_FOOTPRINT_HEIGHTS * OBJECT_HEIGHT_METRES, 6);
    // A point (every vertex equal): its own units.
    expect(placementScale({ min: [3, 3, 3], max: [3, 3, 3] })).toBe(1);
  });
});

describe('external file names', () => {
  it('keeps spaces in URIs, leading and repeated ones too (tinygltf CubeImageUriSpaces)', async () => {
    const { module } = await loadNodeCore();
    for (const name of ['CubeImageUriSpaces.gltf', 'CubeImageUriMultipleSpaces.gltf']) {
      const s = await loadGltfAsset(module, path.join(models, 'tinygltf/CubeImageUriSpaces', name), fromDisk);
      expect(s.images).toHaveLength(1);
      expect(s.images[0]!.mimeType).toBe('image/png');
    }
  });
});
