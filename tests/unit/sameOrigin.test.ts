// URLs from the page's query and from a glTF's JSON are fetched only from the page's
// origin (issue #19): what a link can point the app at.
import { describe, expect, it } from 'vitest';
import { OriginError, sameOriginUrl } from '../../web/src/common/sameOrigin';
import { clipText, describeValue } from '../../web/src/common/untrustedText';
import { GltfError, loadGltfAsset } from '../../web/src/render/gltfAsset';
import { loadNodeCore } from './nodeCore';

const page = 'https://lumicap.example/app/index.html?session=x';

describe('same-origin URLs', () => {
  it('resolves relative paths and same-origin URLs against the page', () => {
    expect(sameOriginUrl('data/sessions/demo.zip', page).href).toBe('https://lumicap.example/app/data/sessions/demo.zip');
    expect(sameOriginUrl('/data/x.zip', page).href).toBe('https://lumicap.example/data/x.zip');
    expect(sameOriginUrl('../models/a.gltf', page).href).toBe('https://lumicap.example/models/a.gltf');
    expect(sameOriginUrl('https://lumicap.example/y.zip', page).href).toBe('https://lumicap.example/y.zip');
  });

  it('refuses other sites, the local network, other ports and schemes', () => {
    for (const url of ['https://evil.example/x.zip', '//evil.example/x.zip', 'http://lumicap.example/x.zip', 'https://lumicap.example:8443/x.zip', 'http://192.168.1.1/admin', 'http://localhost:3000/', 'javascript:alert(1)', 'data:application/zip;base64,UEs=', 'file:///etc/passwd']) {
      expect(() => sameOriginUrl(url, page), url).toThrow(OriginError);
    }
    expect(() => sameOriginUrl('https://evil.example/x', page)).toThrow(/is not on this page's origin \(https:\/\/lumicap.example\)/);
  });

  it('clips what it quotes', () => {
    const e = (() => {
      try {
        sameOriginUrl(`https://evil.example/${'a'.repeat(100_000)}`, page);
      } catch (x) {
        return x as Error;
      }
      return null;
    })()!;
    expect(e.message.length).toBeLessThan(400);
    expect(clipText('abcdef', 5)).toBe('ab...');
    expect(describeValue({ a: 1 })).toBe('an object');
    expect(describeValue('x'.repeat(1000)).length).toBeLessThanOrEqual(62);
  });
});

describe('glTF external URIs', () => {
  const gltf = (uri: string) => new TextEncoder().encode(JSON.stringify({ asset: { version: '2.0' }, buffers: [{ uri, byteLength: 8 }] }));

  it('an external buffer on another origin is refused before any fetch', async () => {
    const { module } = await loadNodeCore();
    const fetched: string[] = [];
    const fetcher = async (u: string) => (fetched.push(u), gltf('https://evil.example/x.bin'));
    await expect(loadGltfAsset(module, 'models/a.gltf', fetcher, page)).rejects.toThrow(GltfError);
    await expect(loadGltfAsset(module, 'models/a.gltf', fetcher, page)).rejects.toThrow(/the model refers to https:\/\/evil.example\/x.bin is not on this page's origin/);
    expect(fetched.every((u) => u === 'https://lumicap.example/app/models/a.gltf')).toBe(true);
  });

  it('an off-origin model URL is refused, a relative URI resolves against the model (not the page)', async () => {
    const { module } = await loadNodeCore();
    const fetched: string[] = [];
    await expect(loadGltfAsset(module, 'https://evil.example/a.glb', async (u) => (fetched.push(u), new Uint8Array()), page)).rejects.toThrow(/not on this page's origin/);
    expect(fetched).toEqual([]);
    const fetcher = async (u: string) => (fetched.push(u), u.endsWith('.gltf') ? gltf('../bin/x.bin') : new Uint8Array(8));
    await expect(loadGltfAsset(module, 'models/m/a.gltf', fetcher, page)).rejects.toThrow(/^models\/m\/a.gltf: /); // no meshes: the core's error
    expect(fetched).toEqual(['https://lumicap.example/app/models/m/a.gltf', 'https://lumicap.example/app/models/bin/x.bin']);
  });
});
