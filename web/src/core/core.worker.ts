// The core's worker (coreWorker.ts): its own wasm core, started on the first request;
// answers each request in order. A request the core rejects is answered with its
// message; a failure to start the core is answered for every request.
import { loadBrowserCore } from './browserCore';
import type { CoreWorkerReply, CoreWorkerRequest } from './coreWorker';
import type { LumicapCoreModule } from './lumicap_core';

let core: Promise<LumicapCoreModule> | null = null;

self.onmessage = (e: MessageEvent<CoreWorkerRequest>) => {
  // Thrown synchronously: the page sees the worker's error event, as with a real crash.
  if (e.data.kind === 'crash') throw new Error('asked to crash (a test of the failure path)');
  void answer(e.data);
};

async function answer(request: Extract<CoreWorkerRequest, { kind: 'registerRotation' }>): Promise<void> {
  let reply: CoreWorkerReply;
  try {
    core ??= loadBrowserCore().then((c) => c.module);
    const module = await core;
    const a = request.args;
    reply = { id: request.id, ok: true, result: module.registerRotation(a.camera, a.map, a.mask, a.width, a.height, a.fx, a.fy, a.cx, a.cy) };
  } catch (err) {
    reply = { id: request.id, ok: false, message: `the core's worker could not register the image: ${(err as Error).message}` };
  }
  (self as unknown as Worker).postMessage(reply);
}
