// Bundles the test-only WebXR runtime (xrTestRuntime.ts: IWER + floor + camera shim)
// into one script for page.addInitScript.
import path from 'node:path';
import { buildSync } from 'esbuild';

let bundled: string | null = null;

export function xrTestRuntimeScript(): string {
  bundled ??= buildSync({
    entryPoints: [path.join(import.meta.dirname, 'xrTestRuntime.ts')],
    bundle: true,
    format: 'iife',
    write: false,
    target: 'es2022',
    logLevel: 'silent',
  }).outputFiles[0]!.text;
  return bundled;
}
