// The core's heavy work off the main thread (issue #16): one module worker per capture
// session with its own instance of the wasm core (OpenCV inside), kept for the session
// (starting a core costs a wasm compile). It runs the drift correction's registrations,
// the radiometry solves (a copy of the session's radiometry store lives there) and the
// bracket calibration. Requests carry their pixels as transferred buffers and answer
// asynchronously, in order. A worker that throws, cannot start or dies ends every
// request in flight with a message and refuses the later ones (the capture goes on: the
// drift uncorrected, the radiometry solved on the main thread); the next session makes a
// new worker.
import type { BracketCalibrationData, LumicapCoreModule, RadiometryOptionsData, RadiometrySolution, ResponseModelData, ResponseTableData, RotationRegistrationResult } from './lumicap_core';
import { clipText } from '../common/untrustedText';

/** A registration's inputs: rotation_registration.h (OpenCV-convention intrinsics). */
export interface RegistrationRequest {
  camera: Float32Array;
  map: Float32Array;
  mask: Uint8Array;
  width: number;
  height: number;
  fx: number;
  fy: number;
  cx: number;
  cy: number;
}

/** A thumbnail for the worker's radiometry store (RadiometryStoreHandle.addImage's arguments). */
export interface RadiometryImage {
  id: number;
  pose: number[];
  intrinsics: number[];
  rgb: Uint8Array;
  width: number;
  height: number;
  group: number;
}

/**
 * A solve of the worker's store: the options as the main thread's store would take them,
 * except that a response the source gives (`knownInverse`) is fitted there into the prior
 * (an OpenCV fit), and a null prior is sRGB (fitted there too).
 */
export interface RadiometrySolveRequest {
  options: Omit<RadiometryOptionsData, 'prior'>;
  prior: ResponseModelData | null;
  knownInverse: ResponseTableData | null;
}

/**
 * The prior a radiometry solve fixes the response's exponent with: fitted to the source's
 * response when it gives one, else the calibration, else sRGB (both fits are OpenCV's:
 * made where the solve runs, the worker or, in its fallback, the main thread).
 */
export function solvePrior(module: LumicapCoreModule, knownInverse: ResponseTableData | null, prior: ResponseModelData | null): ResponseModelData {
  if (knownInverse) {
    const fit = module.responseModelFromTable(knownInverse);
    if (fit.ok) return fit.model;
  }
  return prior ?? module.responseModelSrgb();
}

/** A bracket for the calibration (calibrateFromBracket's arguments, RGBA8 images). */
export interface BracketRequest {
  images: Uint8Array[];
  width: number;
  height: number;
  seconds: number[];
}

export type CoreWorkerRequest =
  | { id: number; kind: 'registerRotation'; args: RegistrationRequest }
  | { id: number; kind: 'radiometryAdd'; store: number; args: RadiometryImage }
  | { id: number; kind: 'radiometryRemove'; store: number; imageId: number }
  | { id: number; kind: 'radiometrySolve'; store: number; args: RadiometrySolveRequest }
  | { id: number; kind: 'radiometryDispose'; store: number }
  | { id: number; kind: 'calibrateBracket'; args: BracketRequest }
  | { id: number; kind: 'crash' };
export type CoreWorkerReply = { id: number; ok: true; result: unknown } | { id: number; ok: false; message: string };

/** The worker's answer to a solve: the solution and the options it was made with (the main thread's store adopts both). */
export interface RadiometrySolveReply {
  solution: RadiometrySolution;
  options: RadiometryOptionsData;
}

export class CoreWorkerError extends Error {
  override name = 'CoreWorkerError';
}

/** A silent worker after this long is taken for dead (a registration takes tens of ms). */
export const CORE_WORKER_TIMEOUT_MS = 30_000;

export class CoreWorker {
  private worker: Worker | null = null;
  private nextId = 1;
  private readonly pending = new Map<number, { resolve: (r: unknown) => void; reject: (e: Error) => void; timer: ReturnType<typeof setTimeout> }>();
  private nextStore = 1;
  /** Why the worker is gone (null while it works): every later request is refused with it. */
  failure: string | null = null;

  constructor(private readonly create: () => Worker = () => new Worker(new URL('./core.worker.ts', import.meta.url), { type: 'module', name: 'lumicap core' })) {}

  get inFlight(): number {
    return this.pending.size;
  }

  /** Posts a registration to the worker (rotation_registration.h runs there). */
  requestRegistration(args: RegistrationRequest): Promise<RotationRegistrationResult> {
    return this.send({ id: this.nextId++, kind: 'registerRotation', args }, [args.camera.buffer as ArrayBuffer, args.map.buffer as ArrayBuffer, args.mask.buffer as ArrayBuffer]);
  }

  /** A new radiometry store in the worker: its key for the requests below. */
  newRadiometryStore(): number {
    return this.nextStore++;
  }

  /** A thumbnail into the worker's store (its pixels transferred); '' or why the store refused it. */
  radiometryAdd(store: number, image: RadiometryImage): Promise<string> {
    return this.send({ id: this.nextId++, kind: 'radiometryAdd', store, args: image }, [image.rgb.buffer as ArrayBuffer]);
  }

  radiometryRemove(store: number, imageId: number): Promise<boolean> {
    return this.send({ id: this.nextId++, kind: 'radiometryRemove', store, imageId }, []);
  }

  /** A solve over every image the worker's store holds when the request arrives (the ones posted before it). */
  radiometrySolve(store: number, args: RadiometrySolveRequest): Promise<RadiometrySolveReply> {
    return this.send({ id: this.nextId++, kind: 'radiometrySolve', store, args }, []);
  }

  radiometryDispose(store: number): void {
    if (this.failure || !this.worker) return;
    this.send({ id: this.nextId++, kind: 'radiometryDispose', store }, []).catch(() => undefined);
  }

  /** The bracket calibration (AlignMTB, Debevec and Malik) in the worker. */
  calibrateBracket(args: BracketRequest): Promise<BracketCalibrationData> {
    return this.send({ id: this.nextId++, kind: 'calibrateBracket', args }, []);
  }

  /** Makes the worker throw (tests of the failure path). */
  crashForTest(): Promise<unknown> {
    return this.send({ id: this.nextId++, kind: 'crash' }, []);
  }

  private send<T>(request: CoreWorkerRequest, transfer: Transferable[]): Promise<T> {
    if (this.failure) return Promise.reject(new CoreWorkerError(this.failure));
    if (!this.worker) {
      try {
        this.worker = this.create();
      } catch (e) {
        this.fail(`the core's worker could not start (${clipText((e as Error).message, 160)})`);
        return Promise.reject(new CoreWorkerError(this.failure!));
      }
      this.worker.onmessage = (e: MessageEvent<CoreWorkerReply>) => this.answer(e.data);
      this.worker.onmessageerror = () => this.fail("the core's worker sent an answer that could not be read");
      this.worker.onerror = (e: ErrorEvent) => {
        e.preventDefault();
        this.fail(`the core's worker failed (${clipText(e.message || 'no message', 160)})`);
      };
    }
    return new Promise<T>((resolve, reject) => {
      const timer = setTimeout(() => this.fail(`the core's worker stopped answering after ${CORE_WORKER_TIMEOUT_MS / 1000} s`), CORE_WORKER_TIMEOUT_MS);
      this.pending.set(request.id, { resolve: resolve as (r: unknown) => void, reject, timer });
      this.worker!.postMessage(request, transfer);
    });
  }

  private answer(reply: CoreWorkerReply): void {
    const p = this.pending.get(reply.id);
    if (!p) return;
    clearTimeout(p.timer);
    this.pending.delete(reply.id);
    if (reply.ok) p.resolve(reply.result);
    else p.reject(new CoreWorkerError(reply.message));
  }

  /** The worker is gone: every request in flight and every later one gets `message`. */
  private fail(message: string): void {
    if (this.failure) return;
    this.failure = message;
    this.worker?.terminate();
    this.worker = null;
    for (const p of this.pending.values()) {
      clearTimeout(p.timer);
      p.reject(new CoreWorkerError(message));
    }
    this.pending.clear();
  }

  dispose(): void {
    this.fail('the capture session ended');
  }
}
