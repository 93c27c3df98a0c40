// Parses a glTF off the main thread, in its own instance of the wasm core (tinygltf and
// our checks): a hostile model cannot freeze the page, and the heap it grew goes away
// with the worker (a wasm heap never shrinks). Answers with the scene, its arrays
// transferred, or the error.
import { loadBrowserCore } from '../core/browserCore';
import type { GltfSceneData } from '../core/lumicap_core';
import type { GltfParseReply, GltfParseRequest } from './gltfAsset';

self.onmessage = async (e: MessageEvent<GltfParseRequest>) => {
  const { main, binary, names, files } = e.data;
  let reply: GltfParseReply;
  const transfer: Transferable[] = [];
  try {
    const { module } = await loadBrowserCore();
    const scene: GltfSceneData = module.loadGltf(main, binary, names, files);
    for (const p of scene.primitives) for (const a of [p.positions, p.normals, p.tangents, p.texcoords, p.indices]) transfer.push(a.buffer as ArrayBuffer);
    for (const img of scene.images) transfer.push(img.bytes.buffer as ArrayBuffer);
    reply = { ok: true, scene };
  } catch (err) {
    reply = { ok: false, message: `glTF parsing failed: ${(err as Error).message}` };
  }
  (self as unknown as Worker).postMessage(reply, transfer);
};
