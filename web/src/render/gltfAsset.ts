// Fetches a glTF 2.0 model (.gltf with the files its JSON names, or .glb) and parses it
// in the wasm core (tinygltf). Images come back encoded; the renderer decodes them with
// the browser's codecs.
// Every URL is resolved against the page and fetched only from its origin (the model's
// own URL and each external URI a .gltf names: sameOrigin.ts).
import { OriginError, sameOriginUrl } from '../common/sameOrigin';
import { clipText } from '../common/untrustedText';
import { runWorkerTask } from '../common/workerTask';
import type { GltfSceneData, LumicapCoreModule } from '../core/lumicap_core';

/** Parses the fetched bytes: the core directly (Node, the lab), or in a worker (the app). */
export type GltfParser = (main: Uint8Array, binary: boolean, names: string[], files: Uint8Array[]) => GltfSceneData | Promise<GltfSceneData>;

export interface GltfParseRequest {
  main: Uint8Array;
  binary: boolean;
  names: string[];
  files: Uint8Array[];
}
export type GltfParseReply = { ok: true; scene: GltfSceneData } | { ok: false; message: string };

/** The app's parser: a fresh worker with its own wasm core per model (gltfParse.worker.ts). */
export const parseGltfInWorker: GltfParser = async (main, binary, names, files) => {
  const transfer = [main, ...files].map((b) => b.buffer as ArrayBuffer).filter((b, i, all) => all.indexOf(b) === i);
  let reply: GltfParseReply;
  try {
    reply = await runWorkerTask<GltfParseRequest, GltfParseReply>(() => new Worker(new URL('./gltfParse.worker.ts', import.meta.url), { type: 'module', name: 'lumicap glTF parser' }), { main, binary, names, files }, transfer, 'the model could not be parsed');
  } catch (e) {
    throw new GltfError((e as Error).message);
  }
  if (!reply.ok) throw new GltfError(reply.message);
  return reply.scene;
};

export class GltfError extends Error {
  override name = 'GltfError';
}

/** Longer URIs are no file name (browsers and servers refuse far shorter request lines). */
export const MAX_URI_CHARS = 2048;

export type Fetcher = (url: string) => Promise<Uint8Array>;

export const fetchBytes: Fetcher = async (url) => {
  let r: Response;
  try {
    r = await fetch(url);
  } catch (e) {
    throw new GltfError(`could not fetch ${clipText(url, 120)}: ${(e as Error).message}`);
  }
  if (!r.ok) throw new GltfError(`could not fetch ${clipText(url, 120)}: HTTP ${r.status}`);
  return new Uint8Array(await r.arrayBuffer());
};

/** The URIs of external files (buffers and images, not data: URIs) a .gltf names. */
export function externalUris(json: unknown): string[] {
  const j = json as { buffers?: Array<{ uri?: unknown }>; images?: Array<{ uri?: unknown }> };
  const uris = [...(j.buffers ?? []), ...(j.images ?? [])].map((e) => e.uri).filter((u): u is string => typeof u === 'string' && !u.startsWith('data:'));
  return [...new Set(uris)];
}

function resolve(uri: string, base: string, what: string): string {
  try {
    // Spaces as written (files name images " 2x2 image.png"): the URL parser would drop a
    // leading or trailing one, so they are percent-encoded first.
    return sameOriginUrl(uri.replace(/ /g, '%20'), base).href;
  } catch (e) {
    if (e instanceof OriginError) throw new GltfError(`${what} ${e.message}`);
    throw e;
  }
}

/**
 * `pageUrl` is the page's address (the origin everything must come from); under Node,
 * where there is no page, a file: URL (file paths then resolve as on disk).
 */
export async function loadGltfAsset(parser: LumicapCoreModule | GltfParser, url: string, fetcher: Fetcher = fetchBytes, pageUrl: string = globalThis.location?.href ?? 'file:///'): Promise<GltfSceneData> {
  const parse: GltfParser = typeof parser === 'function' ? parser : (m, b, n, f) => parser.loadGltf(m, b, n, f);
  const name = clipText(url, 120);
  const mainUrl = resolve(url, pageUrl, 'model');
  const main = await fetcher(mainUrl);
  const binary = main.length >= 4 && main[0] === 0x67 && main[1] === 0x6c && main[2] === 0x54 && main[3] === 0x46; // "glTF"
  const names: string[] = [];
  const files: Uint8Array[] = [];
  const missing = new Map<string, string>(); // URI -> why it could not be fetched
  if (!binary) {
    let json: unknown;
    try {
      json = JSON.parse(new TextDecoder().decode(main));
    } catch (e) {
      throw new GltfError(`${name} is neither a .glb nor valid glTF JSON: ${clipText((e as Error).message, 160)}`);
    }
    for (const uri of externalUris(json)) {
      if (uri.length > MAX_URI_CHARS) throw new GltfError(`${name} refers to an external file by a URI of ${uri.length} characters (at most ${MAX_URI_CHARS}): ${clipText(uri, 60)}`);
      const fileUrl = resolve(uri, mainUrl, 'the model refers to');
      try {
        files.push(await fetcher(fileUrl));
        names.push(uri);
      } catch (e) {
        // Left to the core: a file that is broken in other ways is refused for those first.
        missing.set(uri, (e as Error).message);
      }
    }
  }
  const scene = await parse(main, binary, names, files);
  if (scene.error) {
    const notProvided = [...missing.keys()].find((uri) => scene.error.includes(`'${clipText(uri, 80)}' was not provided`) || scene.error.includes(`File not found : ${uri}`));
    throw new GltfError(notProvided ? missing.get(notProvided)! : `${name}: ${scene.error}`);
  }
  return scene;
}
