// The architecture's one rule, checked on the source: data flows
//   source -> core decision -> GPU capture -> IBL -> exports -> rendering -> UI -> library / app
// (the library, web/src/lib, is the app's peer for other pages; the examples use it)
// and imports only point down that chain. Below the chain sit the shared maths (common)
// and the WebGL2 helpers and passes (gpu); the lab (eval, bench, test harness) sits on
// top and may use anything. A module may import its own layer or any lower one.
import fs from 'node:fs';
import path from 'node:path';
import { describe, expect, it } from 'vitest';

const SRC = path.resolve(import.meta.dirname, '..', '..', 'web', 'src');
const LAYERS = ['common', 'gpu', 'sources', 'core', 'capture', 'ibl', 'export', 'render', 'ui', 'lib', 'app', 'examples', 'lab'] as const;

function layerOf(file: string): number {
  const top = path.relative(SRC, file).split(path.sep)[0]!;
  const rank = (LAYERS as readonly string[]).indexOf(top);
  if (rank < 0) throw new Error(`${path.relative(SRC, file)} is in no layer (web/src/<layer>/...): add it to LAYERS or move it`);
  return rank;
}

function sourceFiles(dir: string): string[] {
  return fs.readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const p = path.join(dir, e.name);
    if (e.isDirectory()) return sourceFiles(p);
    return /\.ts$/.test(e.name) ? [p] : [];
  });
}

/** Relative imports of a module's text that resolve inside web/src (static, type-only, side-effect and dynamic). */
function importsOf(file: string, text: string): string[] {
  const specifiers = [...text.matchAll(/(?:^|\n)\s*(?:import|export)\b[^'"]*?\bfrom\s*'([^']+)'|(?:^|\n)\s*import\s*'([^']+)'|import\(\s*'([^']+)'\s*\)/g)].map((m) => m[1] ?? m[2] ?? m[3]!);
  return specifiers
    .filter((s) => s.startsWith('.'))
    .map((s) => path.resolve(path.dirname(file), s.replace(/\?raw$/, '')))
    .filter((p) => p.startsWith(SRC + path.sep))
    .map((p) => (fs.existsSync(`${p}.ts`) ? `${p}.ts` : p));
}

/** Upward imports among web/src's modules, plus `extra` (path -> text: modules checked as if they were there). */
export function upwardImports(extra: Record<string, string> = {}): string[] {
  const out: string[] = [];
  const texts = new Map<string, string>(sourceFiles(SRC).map((f) => [f, fs.readFileSync(f, 'utf8')]));
  for (const [f, text] of Object.entries(extra)) texts.set(f, text);
  for (const [file, text] of texts) {
    const from = layerOf(file);
    for (const target of importsOf(file, text)) {
      if (target.endsWith('.d.ts') || !target.endsWith('.ts')) continue;
      const to = layerOf(target);
      if (to > from) out.push(`${path.relative(SRC, file)} (${LAYERS[from]}) imports ${path.relative(SRC, target)} (${LAYERS[to]})`);
    }
  }
  return out;
}

describe('layers', () => {
  it('every import points down the chain (or stays in its layer)', () => {
    expect(upwardImports()).toEqual([]);
  });

  it('the check finds an upward import (it can fail)', () => {
    // A module that is not on disk (nothing is written into the source tree).
    const probe = path.join(SRC, 'common', '__layer_probe__.ts');
    const found = upwardImports({ [probe]: "import type { CaptureSession } from '../capture/captureSession';\nimport '../render/sceneRenderer';\nexport type X = CaptureSession;\n" });
    expect(found).toContain('common/__layer_probe__.ts (common) imports capture/captureSession.ts (capture)');
    expect(found).toContain('common/__layer_probe__.ts (common) imports render/sceneRenderer.ts (render)');
  });
});

/** Files that call one of the core's OpenCV image-alignment entry points (`.registerRotation(`, `.alignEcc(`). */
export function eccCallers(extra: Record<string, string> = {}): string[] {
  return callersOf(/\.(registerRotation|alignEcc)\(/, extra);
}

/**
 * Files that call one of the core's other OpenCV entry points (opencv_entries.h): the
 * bracket calibration, the response fit (`responseModelFromTable`, `responseModelSrgb`)
 * and a radiometry store's solve (`store.solve(`).
 */
export function radiometryOpenCvCallers(extra: Record<string, string> = {}): string[] {
  return callersOf(/\.(calibrateFromBracket|responseModelFromTable|responseModelSrgb)\(|\bstore\.solve\(/, extra);
}

function callersOf(pattern: RegExp, extra: Record<string, string>): string[] {
  const texts = new Map<string, string>(sourceFiles(SRC).map((f) => [f, fs.readFileSync(f, 'utf8')]));
  for (const [f, text] of Object.entries(extra)) texts.set(f, text);
  return [...texts].filter(([f, text]) => !f.endsWith('.d.ts') && pattern.test(text)).map(([f]) => path.relative(SRC, f)).sort();
}

describe('the core worker (issue #16)', () => {
  it("ECC runs in the core's worker only, besides the page's one start-up self-check and the lab", () => {
    // The capture reaches registration through core/coreWorker.ts (a message), never the
    // main thread's core: the only calls of the entry points are the worker's own, the
    // self-check's one alignEcc when the page starts, and the lab's measurements.
    expect(eccCallers().filter((f) => !f.startsWith('lab/'))).toEqual(['core/core.worker.ts', 'core/selfCheck.ts']);
  });

  it('the check finds a main-thread call (it can fail)', () => {
    const probe = path.join(SRC, 'capture', '__ecc_probe__.ts');
    expect(eccCallers({ [probe]: 'export const f = (core: { registerRotation(): void }) => core.registerRotation();\n' })).toContain('capture/__ecc_probe__.ts');
  });

  it('the radiometry solves and the calibration call OpenCV in the worker, or on the main thread only as the fallbacks', () => {
    // pixelRadiometry.ts solves on the main thread only with radiometryThread 'main' or
    // after the worker failed; calibration.ts calibrates there only after the worker
    // failed (and the eval's lab calibrates its bracket directly); coreWorker.ts's
    // solvePrior is the prior's fit, called by the worker and by that fallback.
    // e2e/live-ar.spec.ts counts the main thread's calls at run time (mainThreadOpenCvCalls).
    expect(radiometryOpenCvCallers().filter((f) => !f.startsWith('lab/'))).toEqual(['app/calibration.ts', 'capture/pixelRadiometry.ts', 'core/core.worker.ts', 'core/coreWorker.ts']);
    const probe = path.join(SRC, 'capture', '__solve_probe__.ts');
    expect(radiometryOpenCvCallers({ [probe]: 'export const f = (store: { solve(): void }) => store.solve();\n' })).toContain('capture/__solve_probe__.ts');
  });
});
