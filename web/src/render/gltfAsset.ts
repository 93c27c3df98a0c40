// Fetches a glTF 2.0 model (.gltf with the files its JSON names, or .glb) and parses it
// in the wasm core (tinygltf). Images come back encoded; the renderer decodes them with
// the browser's codecs.
import type { GltfSceneData, LumicapCoreModule } from '../core/lumicap_core';

export class GltfError extends Error {
  override name = 'GltfError';
}

export type Fetcher = (url: string) => Promise<Uint8Array>;

export const fetchBytes: Fetcher = async (url) => {
  let r: Response;
  try {
    r = await fetch(url);
  } catch (e) {
    throw new GltfError(`could not fetch ${url}: ${(e as Error).message}`);
  }
  if (!r.ok) throw new GltfError(`could not fetch ${url}: HTTP ${r.status}`);
  return new Uint8Array(await r.arrayBuffer());
};

/** The URIs of external files (buffers and images, not data: URIs) a .gltf names. */
export function externalUris(json: unknown): string[] {
  const j = json as { buffers?: Array<{ uri?: unknown }>; images?: Array<{ uri?: unknown }> };
  const uris = [...(j.buffers ?? []), ...(j.images ?? [])].map((e) => e.uri).filter((u): u is string => typeof u === 'string' && !u.startsWith('data:'));
  return [...new Set(uris)];
}

export async function loadGltfAsset(core: LumicapCoreModule, url: string, fetcher: Fetcher = fetchBytes): Promise<GltfSceneData> {
  const main = await fetcher(url);
  const binary = main.length >= 4 && main[0] === 0x67 && main[1] === 0x6c && main[2] === 0x54 && main[3] === 0x46; // "glTF"
  const names: string[] = [];
  const files: Uint8Array[] = [];
  if (!binary) {
    let json: unknown;
    try {
      json = JSON.parse(new TextDecoder().decode(main));
    } catch (e) {
      throw new GltfError(`${url} is neither a .glb nor valid glTF JSON: ${(e as Error).message}`);
    }
    const base = url.slice(0, url.lastIndexOf('/') + 1);
    for (const uri of externalUris(json)) {
      names.push(uri);
      files.push(await fetcher(base + uri));
    }
  }
  const scene = core.loadGltf(main, binary, names, files);
  if (scene.error) throw new GltfError(`${url}: ${scene.error}`);
  return scene;
}
