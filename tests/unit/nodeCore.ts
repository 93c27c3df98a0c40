// Loads the Node build of the wasm core (web/generated/lumicap_core_node.cjs) for unit
// tests. The bytes are handed over directly, so the emscripten loader never calls
// fetch (which fails on file paths in Node 20).
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { type LoadedCore, loadCoreFromBytes } from '../../web/src/core/coreModule';
import type { LumicapCoreFactory } from '../../web/src/core/lumicap_core';

const generated = path.resolve(__dirname, '..', '..', 'web', 'generated');
let cached: Promise<LoadedCore> | null = null;

export function loadNodeCore(): Promise<LoadedCore> {
  if (!cached) {
    const file = path.join(generated, 'lumicap_core_node.cjs');
    if (!fs.existsSync(file)) throw new Error(`${file} is missing: run npm run build`);
    const factory = createRequire(import.meta.url)(file) as LumicapCoreFactory;
    cached = loadCoreFromBytes(factory, new Uint8Array(fs.readFileSync(path.join(generated, 'lumicap_core_node.wasm'))));
  }
  return cached;
}
