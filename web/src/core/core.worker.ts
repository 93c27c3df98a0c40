// The core's worker (coreWorker.ts): its own wasm core, started on the first request;
// answers each request in order. A request the core rejects is answered with its
// message; a failure to start the core is answered for every request.
import { loadBrowserCore } from './browserCore';
import { type CoreWorkerReply, type CoreWorkerRequest, type RadiometrySolveReply, solvePrior } from './coreWorker';
import type { LumicapCoreModule, RadiometryStoreHandle, ResponseModelData } from './lumicap_core';

let core: Promise<LumicapCoreModule> | null = null;
/** The radiometry stores of the main thread's sessions, by key, each with its prior once fitted. */
const stores = new Map<number, { store: RadiometryStoreHandle; prior: ResponseModelData | null }>();

self.onmessage = (e: MessageEvent<CoreWorkerRequest>) => {
  // Thrown synchronously: the page sees the worker's error event, as with a real crash.
  if (e.data.kind === 'crash') throw new Error('asked to crash (a test of the failure path)');
  void answer(e.data);
};

function storeOf(module: LumicapCoreModule, key: number) {
  let s = stores.get(key);
  if (!s) stores.set(key, (s = { store: new module.RadiometryStore(), prior: null }));
  return s;
}

function run(module: LumicapCoreModule, request: Exclude<CoreWorkerRequest, { kind: 'crash' }>): unknown {
  switch (request.kind) {
    case 'registerRotation': {
      const a = request.args;
      return module.registerRotation(a.camera, a.map, a.mask, a.width, a.height, a.fx, a.fy, a.cx, a.cy);
    }
    case 'radiometryAdd': {
      const a = request.args;
      return storeOf(module, request.store).store.addImage(a.id, a.pose, a.intrinsics, a.rgb, a.width, a.height, 0, a.group);
    }
    case 'radiometryRemove':
      return storeOf(module, request.store).store.removeImage(request.imageId);
    case 'radiometrySolve': {
      const s = storeOf(module, request.store);
      s.prior ??= solvePrior(module, request.args.knownInverse, request.args.prior);
      const options = { ...request.args.options, prior: s.prior };
      const reply: RadiometrySolveReply = { solution: s.store.solve(options), options };
      return reply;
    }
    case 'radiometryDispose':
      stores.get(request.store)?.store.delete();
      return stores.delete(request.store);
    case 'calibrateBracket': {
      const a = request.args;
      return module.calibrateFromBracket(a.images, a.width, a.height, 4, a.seconds, 'paper');
    }
  }
}

const WHAT: Record<Exclude<CoreWorkerRequest['kind'], 'crash'>, string> = {
  registerRotation: 'register the image',
  radiometryAdd: 'store the thumbnail',
  radiometryRemove: 'remove the thumbnail',
  radiometrySolve: 'solve the radiometry',
  radiometryDispose: 'free the radiometry store',
  calibrateBracket: 'calibrate the bracket',
};

async function answer(request: Exclude<CoreWorkerRequest, { kind: 'crash' }>): Promise<void> {
  let reply: CoreWorkerReply;
  try {
    core ??= loadBrowserCore().then((c) => c.module);
    const module = await core;
    reply = { id: request.id, ok: true, result: run(module, request) };
  } catch (err) {
    reply = { id: request.id, ok: false, message: `the core's worker could not ${WHAT[request.kind]}: ${(err as Error).message}` };
  }
  (self as unknown as Worker).postMessage(reply);
}
