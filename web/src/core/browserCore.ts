// The browser's entry to the core: Vite resolves the generated module and emits
// the .wasm as a hashed asset.
import createLumicapCore from '../../generated/lumicap_core.mjs';
import wasmUrl from '../../generated/lumicap_core.wasm?url';
import { type LoadedCore, loadCoreFromUrl } from './coreModule';
import type { LumicapCoreFactory } from './lumicap_core';

export function loadBrowserCore(): Promise<LoadedCore> {
  return loadCoreFromUrl(createLumicapCore as LumicapCoreFactory, wasmUrl);
}
