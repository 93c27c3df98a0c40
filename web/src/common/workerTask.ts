// One request in a fresh module worker, which is then terminated: parsing a file off
// the main thread (a hostile file must not freeze the page), with the worker's memory
// (a wasm heap never shrinks) gone when it ends. A worker that throws, cannot start
// or stops answering ends the task with a message; the next task starts a new worker.
import { clipText } from './untrustedText';

export class WorkerTaskError extends Error {
  override name = 'WorkerTaskError';
}

/** Long enough for any file under the caps to parse on a slow phone; a silent worker after that is dead. */
export const WORKER_TASK_TIMEOUT_MS = 120_000;

export function runWorkerTask<Req, Res>(create: () => Worker, request: Req, transfer: Transferable[], what: string, timeoutMs = WORKER_TASK_TIMEOUT_MS): Promise<Res> {
  return new Promise<Res>((resolve, reject) => {
    let worker: Worker;
    try {
      worker = create();
    } catch (e) {
      reject(new WorkerTaskError(`${what}: its worker could not start (${clipText((e as Error).message, 160)})`));
      return;
    }
    const end = (settle: () => void) => {
      clearTimeout(timer);
      worker.terminate();
      settle();
    };
    const timer = setTimeout(() => end(() => reject(new WorkerTaskError(`${what}: its worker stopped answering after ${timeoutMs / 1000} s and was stopped`))), timeoutMs);
    worker.onmessage = (e: MessageEvent<Res>) => end(() => resolve(e.data));
    worker.onmessageerror = () => end(() => reject(new WorkerTaskError(`${what}: its worker's answer could not be read`)));
    worker.onerror = (e: ErrorEvent) => {
      e.preventDefault();
      end(() => reject(new WorkerTaskError(`${what}: its worker failed (${clipText(e.message || 'no message', 160)})`)));
    };
    worker.postMessage(request, transfer);
  });
}
