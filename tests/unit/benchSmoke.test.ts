// A tiny run of the per-frame core benchmark, so the script cannot rot. It also checks
// something real: wasm and native builds of the core make the same keep decisions on
// the same trajectory. (No timing is asserted.)
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { describe, expect, it } from 'vitest';

describe('bench smoke: core per-frame', () => {
  it('runs and wasm and native keep the same frames', () => {
    const script = path.resolve(__dirname, '..', '..', 'tools', 'bench', 'core-per-frame.mjs');
    const out = execFileSync(process.execPath, [script, '3000'], { encoding: 'utf8' });
    const result = JSON.parse(out.trim().split('\n').pop()!);
    expect(result.frames).toBe(3000);
    expect(result.wasmNsPerFrame).toBeGreaterThan(0);
    expect(result.nativeNsPerFrame).toBeGreaterThan(0);
    expect(result.keptWasm).toBeGreaterThan(10);
    expect(result.keptWasm).toBe(result.keptNative);
  });
});
