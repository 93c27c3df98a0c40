#!/usr/bin/env node
// One-command set-up for a bare Debian 12 machine with Node 20 (run as root).
// Idempotent: each step checks a stamp or the system first, so a second run takes seconds.
//   1. Debian packages          (apt-get, only what is missing)
//   2. OpenCV 4.6.0 for wasm    (from Debian's source package, cached outside the repo)
//   3. mesh decoder sources     (Draco and meshoptimizer, Debian's source packages; for wasm)
//   4. npm ci                   (from the committed lockfile)
//   5. assets                   (panoramas, glTF models, trajectory; sha256-checked, cached)
//   6. gltfpack models          (quantised and meshopt-compressed copies of fetched models)
//   7. demo session             (synthetic, from a fetched panorama; cached)
import fs from 'node:fs';
import path from 'node:path';
import { buildOpenCvWasm } from './lib/opencv-wasm.mjs';
import { assetsDir, fetchAssets } from './lib/assets.mjs';
import { unpackDecoderSources } from './lib/decoder-sources.mjs';
import { StepError, fmtSeconds, readStamp, repoRoot, run, sha256File, sha256String, step, writeStamp } from './lib/common.mjs';

export const DEBIAN_PACKAGES = [
  'emscripten', // C++ -> WebAssembly (3.1.6 in bookworm)
  'chromium', // headless e2e tests, eval and bench (never a Playwright browser download)
  'libglm-dev', // maths in the core
  'libtinygltf-dev', // glTF loading in the core
  'nlohmann-json3-dev', // tinygltf's JSON dependency
  'libstb-dev', // stb headers, staged for tinygltf's build
  'libopencv-dev', // OpenCV 4.6.0 for the native tests
  'libgtest-dev', // GoogleTest (native and, from its source, wasm)
  'googletest',
  'clang-14', // libFuzzer with ASan and UBSan for the parsers (npm run fuzz)
  'libclang-rt-14-dev', // clang's sanitizer and libFuzzer runtimes
  'cmake',
  'ninja-build',
  'dpkg-dev', // dpkg-source, to unpack Debian source packages
  'python3-pip', // pip download of PyPI assets
  'ca-certificates',
  'xz-utils',
  'gltfpack', // the quantised and meshopt-compressed test models (what gltfpack users bring)
  'libdraco-dev', // Draco's decoder natively (the reference for the wasm build of its source)
  'libmeshoptimizer-dev', // meshoptimizer's decoder natively (likewise)
];

function missingDebianPackages() {
  return DEBIAN_PACKAGES.filter((p) => {
    try {
      const s = run('dpkg-query', ['-W', '-f=${Status}', p]);
      return !s.includes('install ok installed');
    } catch {
      return true;
    }
  });
}

async function installDebianPackages() {
  const missing = missingDebianPackages();
  if (missing.length === 0) return `all ${DEBIAN_PACKAGES.length} present`;
  if (process.getuid && process.getuid() !== 0) {
    throw new StepError(`missing Debian packages: ${missing.join(' ')}. Run set-up as root, or install them with apt-get.`);
  }
  run('apt-get', ['update', '-q'], { stdio: ['ignore', 'pipe', 'pipe'] });
  run('apt-get', ['install', '-y', '-q', '--no-install-recommends', ...missing], {
    env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' },
  });
  return `installed ${missing.join(' ')}`;
}

async function npmCi() {
  const lock = path.join(repoRoot, 'package-lock.json');
  const stamp = path.join(repoRoot, 'node_modules', '.lumicap-lock-sha256');
  const want = sha256File(lock);
  if (readStamp(stamp) === want) return 'node_modules up to date';
  run('npm', ['ci', '--no-audit', '--no-fund'], { cwd: repoRoot, stdio: ['ignore', 'pipe', 'pipe'] });
  writeStamp(stamp, want);
  return 'installed from package-lock.json';
}

// The bundled demo session: a synthetic session made from a fetched panorama by the
// CPU reference renderer. Remade when the generator or the source code it uses changes.
async function makeDemoSession() {
  const out = path.join(assetsDir, 'sessions', 'demo.zip');
  const inputs = [path.join(repoRoot, 'tools', 'make-demo-session.ts'), ...listFiles(path.join(repoRoot, 'web', 'src', 'sources')), ...listFiles(path.join(repoRoot, 'web', 'src', 'common'))];
  const key = sha256String(inputs.map((f) => `${path.relative(repoRoot, f)}:${sha256File(f)}`).join('\n'));
  const stamp = `${out}.key`;
  if (fs.existsSync(out) && readStamp(stamp) === key) return 'up to date';
  const tsx = path.join(repoRoot, 'node_modules', '.bin', 'tsx');
  const log = run(tsx, [path.join(repoRoot, 'tools', 'make-demo-session.ts'), path.join(assetsDir, 'hdri', 'st_fagans_interior_1k.hdr'), out], { cwd: repoRoot });
  writeStamp(stamp, key);
  return log.trim().split('\n').pop();
}

// What gltfpack (meshoptimizer's glTF optimiser, a common last step before the web)
// makes of two fetched models, for the glTF tests: its default output quantises
// (KHR_mesh_quantization, UVs dequantised through KHR_texture_transform); -c adds
// EXT_meshopt_compression. Remade when the inputs or gltfpack's version change.
export const GLTFPACK_MODELS = [
  { out: 'Duck-quantised.glb', input: 'KhronosSampleModels/Duck/glTF/Duck.gltf', args: [] },
  { out: 'Lantern-quantised.glb', input: 'Lantern/glTF/Lantern.gltf', args: [] },
  { out: 'Duck-meshopt.glb', input: 'KhronosSampleModels/Duck/glTF/Duck.gltf', args: ['-c'] },
  // -cc: meshopt's higher compression, with the OCTAHEDRAL filter on normals and tangents
  { out: 'Lantern-meshopt-cc.glb', input: 'Lantern/glTF/Lantern.gltf', args: ['-cc'] },
  // an animated skinned model: QUATERNION-filtered rotations
  { out: 'CesiumMan-meshopt-cc.glb', input: 'CesiumMan/glTF_Binary/CesiumMan.glb', args: ['-cc'] },
  { out: 'CesiumMan-quantised.glb', input: 'CesiumMan/glTF_Binary/CesiumMan.glb', args: [] },
  // small enough (< 4 KB) to seed the .glb fuzzer (CMakeLists.txt) with meshopt data
  { out: 'fuzz-seeds/Box-meshopt.glb', input: 'Box/glTF_Binary/Box.glb', args: ['-c'] },
];

async function makeGltfpackModels() {
  const models = path.join(assetsDir, 'models');
  const dir = path.join(models, 'gltfpack');
  const version = run('sh', ['-c', 'gltfpack -v 2>&1 || true']).trim().split('\n')[0];
  const key = sha256String([version, ...GLTFPACK_MODELS.map((m) => `${m.out}:${m.args.join(' ')}:${sha256File(path.join(models, m.input))}`)].join('\n'));
  const stamp = path.join(dir, '.key');
  if (readStamp(stamp) === key && GLTFPACK_MODELS.every((m) => fs.existsSync(path.join(dir, m.out)))) return `up to date (${version})`;
  for (const m of GLTFPACK_MODELS) fs.mkdirSync(path.dirname(path.join(dir, m.out)), { recursive: true });
  for (const m of GLTFPACK_MODELS) run('gltfpack', [...m.args, '-i', path.join(models, m.input), '-o', path.join(dir, m.out)], { stdio: ['ignore', 'pipe', 'pipe'] });
  writeStamp(stamp, key);
  return `${GLTFPACK_MODELS.length} models made (${version})`;
}

function listFiles(dir) {
  return fs.readdirSync(dir, { withFileTypes: true }).flatMap((e) => (e.isDirectory() ? listFiles(path.join(dir, e.name)) : [path.join(dir, e.name)])).sort();
}

export async function setup() {
  const t0 = Date.now();
  await step('setup 1/7 Debian packages', installDebianPackages);
  await step('setup 2/7 OpenCV for WebAssembly', buildOpenCvWasm);
  await step('setup 3/7 mesh decoder sources', unpackDecoderSources);
  await step('setup 4/7 npm ci', npmCi);
  await step('setup 5/7 assets', fetchAssets);
  await step('setup 6/7 gltfpack models', makeGltfpackModels);
  await step('setup 7/7 demo session', makeDemoSession);
  writeStamp(path.join(repoRoot, 'build', '.setup-done'), new Date().toISOString());
  console.log(`[lumicap] set-up complete in ${fmtSeconds(Date.now() - t0)}`);
}

if (import.meta.url === `file://${process.argv[1]}`) {
  setup().catch((e) => {
    console.error(`\n[lumicap] set-up failed: ${e instanceof StepError ? e.message : e.stack}`);
    process.exit(1);
  });
}
