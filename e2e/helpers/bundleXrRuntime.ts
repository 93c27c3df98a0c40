// Bundles the test-only WebXR runtime (xrTestRuntime.ts: IWER + floor + camera shim,
// with lumicap's synthetic camera pass) into one script for page.addInitScript. Shader
// sources are imported with Vite's `?raw` suffix; esbuild loads them as text.
import fs from 'node:fs';
import path from 'node:path';
import { type Plugin, build } from 'esbuild';

const rawText: Plugin = {
  name: 'raw-text',
  setup(b) {
    b.onResolve({ filter: /\?raw$/ }, (args) => ({ path: path.resolve(args.resolveDir, args.path.replace(/\?raw$/, '')), namespace: 'raw-text' }));
    b.onLoad({ filter: /.*/, namespace: 'raw-text' }, (args) => ({ contents: fs.readFileSync(args.path, 'utf8'), loader: 'text' }));
  },
};

let bundled: string | null = null;

export async function xrTestRuntimeScript(): Promise<string> {
  bundled ??= (
    await build({
      entryPoints: [path.join(import.meta.dirname, 'xrTestRuntime.ts')],
      bundle: true,
      format: 'iife',
      write: false,
      target: 'es2022',
      logLevel: 'silent',
      plugins: [rawText],
    })
  ).outputFiles[0]!.text;
  return bundled;
}
