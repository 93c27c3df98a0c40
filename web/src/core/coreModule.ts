// Loads the WebAssembly core. The caller gives either a URL (browser) or the bytes
// (Node tests); we fetch the bytes ourselves so a failure names the file and the
// size is known exactly.
import type { LumicapCoreFactory, LumicapCoreModule } from './lumicap_core';

// Every member of the declared API, once: `satisfies` makes the compiler reject a name
// missing from, or not in, LumicapCoreModule (lumicap_core.d.ts).
const CORE_API = {
  buildInfo: true,
  alignEcc: true,
  registerRotation: true,
  enumValues: true,
  defaultSchedulerConfig: true,
  validateSchedulerConfig: true,
  frameLayout: true,
  frameStatusText: true,
  coneDirections: true,
  coneCoveringRadiusDegrees: true,
  cubeFaceDirection: true,
  CaptureScheduler: true,
  loadGltf: true,
  responseModelSrgb: true,
  responseModelFromTable: true,
  responseInverseTable: true,
  calibrateFromBracket: true,
  estimateClippedSources: true,
  RadiometryStore: true,
  openCvEntryCount: true,
} as const satisfies Record<Exclude<keyof LumicapCoreModule, 'HEAPU8'>, true>; // HEAPU8: emscripten's heap view, not a binding

export const CORE_API_NAMES = Object.keys(CORE_API) as Array<keyof typeof CORE_API>;

export interface LoadedCore {
  module: LumicapCoreModule;
  wasmBytes: number;
}

export class CoreLoadError extends Error {
  override name = 'CoreLoadError';
}

export async function loadCoreFromBytes(factory: LumicapCoreFactory, wasm: Uint8Array): Promise<LoadedCore> {
  const logs: string[] = [];
  let module: LumicapCoreModule;
  try {
    module = await factory({ wasmBinary: wasm, printErr: (t) => logs.push(t) });
  } catch (e) {
    throw new CoreLoadError(`the wasm core failed to start: ${String(e)} ${logs.join(' ')}`.trim());
  }
  for (const name of CORE_API_NAMES) {
    if (typeof (module as unknown as Record<string, unknown>)[name] !== 'function') {
      throw new CoreLoadError(`the wasm core has no '${name}': rebuild with npm run build`);
    }
  }
  return { module, wasmBytes: wasm.byteLength };
}

export async function loadCoreFromUrl(factory: LumicapCoreFactory, wasmUrl: string): Promise<LoadedCore> {
  let response: Response;
  try {
    response = await fetch(wasmUrl);
  } catch (e) {
    throw new CoreLoadError(`could not fetch ${wasmUrl}: ${String(e)}`);
  }
  if (!response.ok) throw new CoreLoadError(`could not fetch ${wasmUrl}: HTTP ${response.status}`);
  return loadCoreFromBytes(factory, new Uint8Array(await response.arrayBuffer()));
}
