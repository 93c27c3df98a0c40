#!/usr/bin/env node
// Builds what is stale: the native core and tests, the wasm core (browser and Node
// modules, and the wasm test runner), then the web app. CMake/ninja and Vite decide
// what is stale; a build with nothing to do takes a few seconds.
import fs from 'node:fs';
import path from 'node:path';
import { gzipSync } from 'node:zlib';
import { StepError, buildRoot, cacheRoot, emEnv, repoRoot, run, step } from './lib/common.mjs';
import { opencvWasmDir } from './lib/opencv-wasm.mjs';

export const generatedDir = path.join(repoRoot, 'web', 'generated');

function cmakePreset(preset, baseEnv) {
  // CMakeLists.txt finds the fetched test models through LUMICAP_CACHE: pass it
  // explicitly, so an environment without HOME still configures the right path.
  const env = { ...baseEnv, LUMICAP_CACHE: cacheRoot };
  const binaryDir = path.join(buildRoot, preset);
  if (!fs.existsSync(path.join(binaryDir, 'build.ninja'))) {
    run('cmake', ['--preset', preset], { cwd: repoRoot, env });
  }
  run('cmake', ['--build', '--preset', preset], { cwd: repoRoot, env });
  return binaryDir;
}

export async function buildNative() {
  await step('build native core and tests', () => {
    cmakePreset('native', process.env);
  });
}

// The parsers with clang under libFuzzer, ASan and UBSan (npm run fuzz; their tests
// and a short fuzz run are part of npm test).
export async function buildFuzz() {
  await step('build parsers under ASan and libFuzzer (clang)', () => {
    cmakePreset('fuzz', process.env);
  });
}

export async function buildWasm() {
  await step('build wasm core and tests', () => {
    const env = { ...emEnv, LUMICAP_OPENCV_WASM_DIR: opencvWasmDir() };
    if (!fs.existsSync(path.join(env.LUMICAP_OPENCV_WASM_DIR, '.install-ok'))) {
      throw new StepError('OpenCV for wasm is not built: run npm run setup');
    }
    const dir = cmakePreset('wasm', env);
    fs.mkdirSync(generatedDir, { recursive: true });
    for (const f of ['lumicap_core.mjs', 'lumicap_core.wasm', 'lumicap_core_node.cjs', 'lumicap_core_node.wasm']) {
      const src = path.join(dir, f);
      const dst = path.join(generatedDir, f);
      if (!fs.existsSync(dst) || fs.statSync(src).mtimeMs > fs.statSync(dst).mtimeMs) fs.copyFileSync(src, dst);
    }
    const size = (f) => {
      const bytes = fs.readFileSync(path.join(generatedDir, f));
      return { raw: bytes.length, gzip: gzipSync(bytes, { level: 9 }).length };
    };
    const info = { wasm: size('lumicap_core.wasm'), js: size('lumicap_core.mjs') };
    fs.writeFileSync(path.join(generatedDir, 'build-info.json'), JSON.stringify(info, null, 2));
    return `wasm ${(info.wasm.raw / 1e6).toFixed(2)} MB raw, ${(info.wasm.gzip / 1e6).toFixed(2)} MB gzip`;
  });
}

export async function buildWeb() {
  await step('typecheck (tsc --strict)', () => {
    run(path.join(repoRoot, 'node_modules', '.bin', 'tsc'), ['--noEmit', '-p', 'tsconfig.json'], { cwd: repoRoot });
  });
  await step('build web app (vite)', () => {
    run(path.join(repoRoot, 'node_modules', '.bin', 'vite'), ['build', '--logLevel', 'warn'], { cwd: repoRoot });
  });
  await buildLibrary();
}

// The ES module library beside the app (vite.lib.config.ts): build/lib, with type
// declarations and a package.json, so `npm install <path>/build/lib` gives `lumicap` and
// `lumicap/three`. A copy is served with the app (build/web/lib) for the model-viewer
// example, which loads it as a plain module.
export async function buildLibrary() {
  await step('build library (vite, tsc declarations)', () => {
    const bin = (name) => path.join(repoRoot, 'node_modules', '.bin', name);
    run(bin('vite'), ['build', '-c', 'vite.lib.config.ts', '--logLevel', 'warn'], { cwd: repoRoot });
    run(bin('tsc'), ['-p', 'tsconfig.lib.json'], { cwd: repoRoot });
    const lib = path.join(buildRoot, 'lib');
    const app = JSON.parse(fs.readFileSync(path.join(repoRoot, 'package.json'), 'utf8'));
    const manifest = {
      name: 'lumicap',
      version: app.version,
      description: app.description,
      type: 'module',
      exports: {
        '.': { types: './types/lib/index.d.ts', import: './lumicap.js' },
        './three': { types: './types/lib/three.d.ts', import: './lumicap-three.js' },
      },
      // The exports use three.js's EXR writer, the adapter its PMREM: the user's own copy.
      // (fflate, zod and ktx-parse are bundled in.)
      peerDependencies: { three: app.dependencies.three },
    };
    fs.writeFileSync(path.join(lib, 'package.json'), `${JSON.stringify(manifest, null, 2)}\n`);
    fs.cpSync(lib, path.join(buildRoot, 'web', 'lib'), { recursive: true });
    const js = fs.readFileSync(path.join(lib, 'lumicap.js'));
    return `lumicap.js ${(js.length / 1e3).toFixed(0)} kB raw, ${(gzipSync(js, { level: 9 }).length / 1e3).toFixed(0)} kB gzip, plus the wasm core`;
  });
}

export async function buildAll() {
  await buildNative();
  await buildFuzz();
  await buildWasm();
  await buildWeb();
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const { setup } = await import('./setup.mjs');
  try {
    await setup();
    await buildAll();
  } catch (e) {
    console.error(`\n[lumicap] build failed: ${e instanceof StepError ? e.message : e.stack}`);
    process.exit(1);
  }
}
