// `npm run bench`'s driver, shared with its smoke test (e2e/eval-bench-smoke.spec.ts).
// Page parts (headless Chromium, the built app): prefilter vs three.js PMREM, replay with
// capture on and off, a full probe rebuild. Node parts: the core's per-frame call and ECC
// alignment, wasm vs native; download size against @techstark/opencv-js@4.5.2.
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { gzipSync } from 'node:zlib';
import type { Page } from '@playwright/test';
import { knownHomography, makeTexture, renderWarped } from '../../web/src/core/selfCheck';
import { maxCornerDistance } from '../../web/src/core/warp';
import { stagesText } from './report';
import { prefilterReference } from '../../web/src/ibl/reference/prefilterReference';

const root = path.resolve(import.meta.dirname, '..', '..');
const cacheRoot = process.env['LUMICAP_CACHE'] || path.join(os.homedir(), '.cache', 'lumicap');

export interface BenchOptions {
  /** Panoramas the prefilters are compared on (each at every size). */
  prefilterScenes: string[];
  prefilterSizes: number[];
  repetitions: number;
  /** Directions per face side at which prefilter quality is measured. */
  grid: number;
  /** App query of the session replayed with capture on and off. */
  replayQuery: string;
  /** The same session as a phone's camera gives it (no exposure times, no response: the capture's phone path). */
  phoneReplayQuery: string;
  coreFrames: number;
  eccRepetitions: number;
  /** Fetch @techstark/opencv-js@4.5.2 for the size comparison (network on first use). */
  download: boolean;
  /** The radiance cube's mip chain for ours (`--mip-chain`; default the app's, DEFAULT_MIP_CHAIN). */
  mipChain?: 'generate-mipmap' | 'box' | 'tent';
  /** 'off': everything prefiltered, no compact sources as lights (the first versions'). */
  compactSources?: 'lights' | 'off';
}

// kiara: dawn sky, no sun; rooitou_park: a clear-sky sun; studio_small_03: softboxes. A
// 16 x 16 grid per face (1536 directions) so a sun's highlight is hit by some of them.
export const FULL_BENCH: BenchOptions = {
  prefilterScenes: ['kiara_1_dawn_1k.hdr', 'rooitou_park_1k.hdr', 'studio_small_03_1k.hdr'], prefilterSizes: [128, 256], repetitions: 5, grid: 16,
  replayQuery: 'session=data/sessions/demo.zip', phoneReplayQuery: 'session=data/sessions/demo.zip&camera=phone', coreFrames: 200000, eccRepetitions: 20, download: true,
};

export const SMOKE_BENCH: BenchOptions = {
  prefilterScenes: ['kiara_1_dawn_1k.hdr'], prefilterSizes: [64], repetitions: 1, grid: 4,
  replayQuery: 'synthetic=kiara_1_dawn_1k.hdr&seed=3&duration=6&width=160&height=120&exposure=bracketed&encoding=png&trajectory=look-around&face=32',
  // The synthetic phone camera: auto exposure (a phone's), no metadata given to the capture.
  phoneReplayQuery: 'synthetic=kiara_1_dawn_1k.hdr&seed=3&duration=6&width=160&height=120&exposure=auto&camera=phone&encoding=png&trajectory=look-around&face=32',
  coreFrames: 2000, eccRepetitions: 2, download: false,
};

export interface PrefilterRow {
  scene: string;
  size: number;
  oursMs: number;
  /** Ours stage by stage (mips, sources, level 0, ..), each finished before the next. */
  oursStagesMs: Record<string, number>;
  oursIblMs: number;
  pmremMs: number;
  /** pmrem / ours: how many times faster ours is. */
  speedup: number;
  oursOutputSize: number;
  pmremOutputSize: number;
  /** Relative RMSE against the brute-force GGX convolution, per roughness. */
  oursError: number[];
  pmremError: number[];
  roughness: number[];
}

export interface ReplayRow {
  capture: 'off' | 'hdr';
  /** The pose-drift correction (capture on): 'on' (the app's default) or 'off'; with its registrations. */
  drift: 'on' | 'off';
  registered: number;
  refused: number;
  /** How built maps were copied to the CPU (capture on): 'async' (the app's default) or 'sync'. */
  readback: 'async' | 'sync';
  /** The longest frame of the replay and the 99th percentile (builds, IBL steps and copies land on some frames). */
  longestFrameMs: number;
  p99FrameMs: number;
  /** The longest one frame spent copying built maps to the CPU (ms; 0 with capture off), and by step (request: readPixels; read and convert: 'async' only). */
  longestCopyMs: number;
  longestCopyStepMs: { request: number; read: number; convert: number };
  /** The frames that did copy work (a build's completion in 'sync'; its request, read and conversions in 'async'): how many, and the longest (ms, whole frame). */
  copyFrames: number;
  longestCopyFrameMs: number;
  /** When builds' extractions read back (capture on): 'deferred' (fenced, collected once the fence has passed; the app's default) or 'sync'. */
  extraction: 'deferred' | 'sync';
  /** The frames that extracted a build or finished one (read-back, clipped sources): how many, and the longest (ms, whole frame). */
  extractionFrames: number;
  longestExtractionFrameMs: number;
  /** The longest extraction step (ms of the frame): 'extract' (passes, read request), 'finish' (read-back, clipped sources, upload). */
  longestExtractionStepMs: { extract: number; finish: number };
  /** Deferred reads collected, and those that waited for the GPU (the fence had not passed). */
  extractionReads: { collected: number; waited: number };
  /** The session's camera as recorded (exposure times, response), or as a phone gives it (?camera=phone: both from the pixels). */
  camera: 'recorded' | 'phone';
  /** Where the radiometry solves ran (camera 'phone'): the core's worker (the app's default) or the main thread (?solves=main). */
  solves: 'worker' | 'main';
  radiometrySolves: number;
  /** Calls of the main thread's core into OpenCV from the page API's start (after the self-check) to the replay's end (opencv_entries.h). */
  mainThreadOpenCvCalls: number;
  frames: number;
  sessionSeconds: number;
  wallSeconds: number;
  meanFrameMs: number;
  medianFrameMs: number;
  /** Session seconds processed per wall-clock second. */
  throughput: number;
}

export interface BenchResult {
  prefilter: PrefilterRow[];
  replay: { off: ReplayRow; on: ReplayRow; onDriftOff: ReplayRow; shadow: ShadowPair; onSyncReadback: ReplayRow; onSyncExtraction: ReplayRow; phone: ReplayRow; phoneMainSolves: ReplayRow; meanRatio: number; medianRatio: number };
  rebuild: { faceSize: number; images: number; fill: string; medianMs: number; samplesMs: number[]; flatFillMedianMs: number; ratioToPmrem: number | null };
  core: { frames: number; wasmNsPerFrame: number; nativeNsPerFrame: number; ratio: number; keptWasm: number; keptNative: number };
  ecc: { size: number; repetitions: number; wasmMs: number; nativeMs: number; ratio: number; warpDifferencePx: number; correlation: number };
  download: { coreWasm: SizePair; coreJs: SizePair; coreTotal: SizePair; opencvJs: (SizePair & { sha256: string }) | null; opencvNote: string; ratioRaw: number | null; ratioGzip: number | null };
}

interface SizePair {
  raw: number;
  gzip: number;
}

const decode = (b64: string) => {
  const b = Buffer.from(b64, 'base64');
  return new Float32Array(b.buffer, b.byteOffset, b.byteLength / 4);
};

/** Relative RMSE of samples laid out (6 grid) x grid against reference faces (grid x grid each). */
function gridError(samples: Float32Array, reference: Float32Array[], grid: number): number {
  let sq = 0;
  let ref = 0;
  for (let f = 0; f < 6; f++) for (let j = 0; j < grid; j++) for (let i = 0; i < grid; i++) for (let c = 0; c < 3; c++) {
    const got = samples[(j * 6 * grid + f * grid + i) * 4 + c]!;
    const want = reference[f]![(j * grid + i) * 4 + c]!;
    sq += (got - want) ** 2;
    ref += want ** 2;
  }
  return Math.sqrt(sq / ref);
}

export async function measurePrefilter(page: Page, o: BenchOptions, scene: string, size: number, log: (s: string) => void): Promise<PrefilterRow> {
  const r = await page.evaluate(
    async ({ panorama, size, repetitions, grid, mipChain, compactSources }) => {
      const { gpu, blocks: lab } = window.lumicapLab!;
      const m = await lab.loadPrefilterBench();
      const pano = lab.decodeHdr(new Uint8Array(await (await fetch(`data/hdri/${panorama}`)).arrayBuffer()));
      const b = m.benchPrefilter(gpu, pano, size, repetitions, grid, mipChain ?? undefined, compactSources ?? undefined);
      const enc = lab.floatsToBase64;
      return {
        roughness: m.BENCH_ROUGHNESS, source: b.sourceFaces.map(enc),
        ours: { ms: b.ours.medianMs, samples: b.ours.samples.map(enc), outputSize: b.ours.outputSize, stagesMs: b.ours.stagesMs }, oursIblMs: b.oursIbl.medianMs,
        pmrem: { ms: b.pmrem.medianMs, samples: b.pmrem.samples.map(enc), outputSize: b.pmrem.outputSize },
      };
    },
    { panorama: scene, size, repetitions: o.repetitions, grid: o.grid, mipChain: o.mipChain ?? null, compactSources: o.compactSources ?? null },
  );
  const source = r.source.map(decode);
  const oursError: number[] = [];
  const pmremError: number[] = [];
  r.roughness.forEach((rough, k) => {
    // The slow, obviously-correct reference: every source texel weighted by the GGX lobe.
    const reference = prefilterReference(source, size, o.grid, rough * rough);
    oursError.push(gridError(decode(r.ours.samples[k]!), reference, o.grid));
    pmremError.push(gridError(decode(r.pmrem.samples[k]!), reference, o.grid));
  });
  const pct = (v: number[]) => v.map((x) => (100 * x).toFixed(1)).join(' ');
  log(`prefilter ${scene} ${size}: ours ${r.ours.ms.toFixed(1)} ms, PMREM ${r.pmrem.ms.toFixed(1)} ms; error % ours [${pct(oursError)}], PMREM [${pct(pmremError)}]`);
  log(`  ours by stage (ms, each finished before the next): ${stagesText(r.ours.stagesMs)}`);
  return { scene, size, oursMs: r.ours.ms, oursStagesMs: r.ours.stagesMs, oursIblMs: r.oursIblMs, pmremMs: r.pmrem.ms, speedup: r.pmrem.ms / r.ours.ms, oursOutputSize: r.ours.outputSize, pmremOutputSize: r.pmrem.outputSize, oursError, pmremError, roughness: r.roughness };
}

/**
 * Records performance.now() of every frame the app shows, from the very first (an init
 * script). A string, not a function: tsx (esbuild keepNames) wraps functions in __name()
 * calls that do not exist in the page.
 */
// Each frame's time, and the map-copy steps done by then (a frame whose count grew did copy work).
const RECORD_FRAME_TIMES = `(() => {
  const times = [];
  const copySteps = [];
  const extractionSteps = [];
  let api;
  window.__frameTimes = times;
  window.__openCvAtStart = -1;
  window.__copySteps = copySteps;
  window.__extractionSteps = extractionSteps;
  Object.defineProperty(window, 'lumicap', {
    configurable: true,
    get: () => api,
    set: (value) => { api = value; window.__openCvAtStart = value.state().mainThreadOpenCvCalls; value.on('frame', () => { times.push(performance.now()); copySteps.push(value.debug.cpuCopySteps()); extractionSteps.push(value.debug.extractionSteps()); }); },
  });
})();`;

/** The app replays the session as fast as it can, capture off or on; frame times from its 'frame' events. */
interface ReplayVariant {
  readback?: 'async' | 'sync';
  drift?: 'on' | 'off';
  extraction?: 'deferred' | 'sync';
  camera?: 'recorded' | 'phone';
  solves?: 'worker' | 'main';
  /** The object's shadow on the floor (?shadow=). */
  shadow?: 'on' | 'off';
  /** '0': nothing kept or restored (?keep=0): two runs with the same capture options would otherwise restore the first's probes. */
  keep?: '0' | '1';
}

async function replay(page: Page, o: BenchOptions, capture: 'off' | 'hdr', v: ReplayVariant = {}): Promise<ReplayRow> {
  const { readback = 'async', drift = 'on', extraction = 'deferred', camera = 'recorded', solves = 'worker', shadow = 'on', keep = '1' } = v;
  await page.addInitScript({ content: RECORD_FRAME_TIMES });
  const query = camera === 'phone' ? o.phoneReplayQuery : o.replayQuery;
  await page.goto(`/?${query}&speed=max&model=lantern&capture=${capture}&readback=${readback}&drift=${drift}&extraction=${extraction}&solves=${solves}&shadow=${shadow}&keep=${keep}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.waitForFunction(() => document.body.dataset.playback === 'ended' || !!document.body.dataset.error, null, { timeout: 600000 });
  const r = await page.evaluate(() => {
    const s = window.lumicap!.state().source!;
    const d = window.lumicap!.state().capture?.drift ?? null;
    const c = window.lumicap!.state().capture;
    const recorded = window as unknown as { __frameTimes: number[]; __copySteps: number[]; __extractionSteps: number[]; __openCvAtStart: number };
    const openCv = window.lumicap!.state().mainThreadOpenCvCalls - recorded.__openCvAtStart;
    const radiometrySolves = window.lumicap!.state().radiometry?.solves ?? 0;
    const x = c?.extraction ?? { longestStepMs: { extract: 0, finish: 0 }, reads: { collected: 0, waited: 0 } };
    return { error: document.body.dataset.error ?? '', longestCopyMs: c?.longestCopyMs ?? 0, longestCopyStepMs: c?.longestCopyStepMs ?? { request: 0, read: 0, convert: 0 }, clock: recorded.__frameTimes, copySteps: recorded.__copySteps, extractionSteps: recorded.__extractionSteps, extractionStepMs: x.longestStepMs, extractionReads: x.reads, label: s.label, registered: d?.registered ?? 0, refused: d?.refused ?? 0, openCv, radiometrySolves };
  });
  if (r.error) throw new Error(`replay failed: ${r.error}`);
  if (r.clock.length < 2) throw new Error(`replay recorded ${r.clock.length} frame events (the frame-time recorder did not run)`);
  const session = await sessionSpan(page, query);
  const frameMs = r.clock.slice(1).map((t, i) => t - r.clock[i]!);
  const copyFrameMs = frameMs.filter((_, i) => r.copySteps[i + 1]! > r.copySteps[i]!);
  const extractionFrameMs = frameMs.filter((_, i) => r.extractionSteps[i + 1]! > r.extractionSteps[i]!);
  const intervals = [...frameMs].sort((a, b) => a - b);
  const wall = (r.clock[r.clock.length - 1]! - r.clock[0]!) / 1000;
  return { capture, drift: capture === 'off' ? 'off' : drift, registered: r.registered, refused: r.refused, readback, longestCopyMs: r.longestCopyMs, longestCopyStepMs: r.longestCopyStepMs, copyFrames: copyFrameMs.length, longestCopyFrameMs: copyFrameMs.length ? Math.max(...copyFrameMs) : 0, extraction, extractionFrames: extractionFrameMs.length, longestExtractionFrameMs: extractionFrameMs.length ? Math.max(...extractionFrameMs) : 0, longestExtractionStepMs: r.extractionStepMs, extractionReads: r.extractionReads, camera, solves, radiometrySolves: r.radiometrySolves, mainThreadOpenCvCalls: r.openCv, longestFrameMs: intervals[intervals.length - 1]!, p99FrameMs: intervals[Math.floor(0.99 * (intervals.length - 1))]!, frames: r.clock.length, sessionSeconds: session, wallSeconds: wall, meanFrameMs: (wall * 1000) / intervals.length, medianFrameMs: intervals[Math.floor(intervals.length / 2)]!, throughput: session / wall };
}

/** First to last frame time of the session in `query` (in the lab). */
async function sessionSpan(page: Page, query: string): Promise<number> {
  await openLabPage(page);
  return page.evaluate(async (query) => {
    const { gpu, blocks: lab } = window.lumicapLab!;
    const source = await lab.sourceFromUrl(`?${query}`, gpu);
    const span = source.timestampOf(source.frameCount - 1) - source.timestampOf(0);
    source.dispose();
    return span;
  }, query);
}

async function openLabPage(page: Page): Promise<void> {
  await page.goto('/lab.html');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
}

/** The session through a capture in the lab, then the probe with the most kept images rebuilt, timed. */
async function rebuild(page: Page, o: BenchOptions) {
  await openLabPage(page);
  return page.evaluate(async ({ query, repetitions }) => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    const source = await lab.sourceFromUrl(`?${query}`, gpu);
    const ibl = new lab.IblProcessor(gpu);
    const face = Number(new URLSearchParams(query).get('face') ?? 128);
    const pipeline = await lab.captureSource(gpu, core, ibl, source, { faceSize: face });
    const r = lab.timeRebuild(gl, pipeline, repetitions);
    pipeline.dispose();
    ibl.dispose();
    source.dispose();
    return r;
  }, { query: o.replayQuery, repetitions: o.repetitions });
}

export function coreBench(frames: number) {
  const out = execFileSync(process.execPath, [path.join(root, 'tools', 'bench', 'core-per-frame.mjs'), String(frames)], { encoding: 'utf8' });
  return JSON.parse(out.trim().split('\n').pop()!) as BenchResult['core'];
}

export async function eccBench(repetitions: number): Promise<BenchResult['ecc']> {
  const size = 128;
  const waves = makeTexture(7);
  const templ = renderWarped(waves, [1, 0, 0, 0, 1, 0, 0, 0, 1], size, size);
  const input = renderWarped(waves, knownHomography(), size, size);
  const pairFile = path.join(os.tmpdir(), `lumicap-ecc-pair-${process.pid}.f32`);
  const pair = new Float32Array(2 * size * size);
  pair.set(templ, 0);
  pair.set(input, size * size);
  fs.writeFileSync(pairFile, new Uint8Array(pair.buffer));
  const native = JSON.parse(execFileSync(path.join(root, 'build', 'native', 'lumicap_bench_ecc'), [pairFile, String(size), String(size), String(repetitions)], { encoding: 'utf8' }).trim());
  fs.rmSync(pairFile);
  const generated = path.join(root, 'web', 'generated');
  const factory = createRequire(import.meta.url)(path.join(generated, 'lumicap_core_node.cjs'));
  const core = await factory({ wasmBinary: fs.readFileSync(path.join(generated, 'lumicap_core_node.wasm')) });
  const align = () => core.alignEcc(templ, input, size, size, 3, 200, 1e-7); // homography, as the native half
  let r = align(); // warm-up
  const ms: number[] = [];
  for (let k = 0; k < repetitions; k++) {
    const t0 = performance.now();
    r = align();
    ms.push(performance.now() - t0);
  }
  ms.sort((a, b) => a - b);
  const wasmMs = ms[Math.floor(ms.length / 2)]!;
  if (!r.ok || !native.ok) throw new Error(`ECC failed: wasm ${r.error}, native ok=${native.ok}`);
  return { size, repetitions, wasmMs, nativeMs: native.msPerAlign, ratio: wasmMs / native.msPerAlign, warpDifferencePx: maxCornerDistance(r.warp, native.warp, size, size), correlation: r.correlation };
}

const sizes = (bytes: Buffer): SizePair => ({ raw: bytes.length, gzip: gzipSync(bytes, { level: 9 }).length });

export function downloadSizes(fetchOpenCv: boolean): BenchResult['download'] {
  const generated = path.join(root, 'web', 'generated');
  const wasm = fs.readFileSync(path.join(generated, 'lumicap_core.wasm'));
  const js = fs.readFileSync(path.join(generated, 'lumicap_core.mjs'));
  const coreWasm = sizes(wasm);
  const coreJs = sizes(js);
  const coreTotal = { raw: coreWasm.raw + coreJs.raw, gzip: coreWasm.gzip + coreJs.gzip };
  let opencvJs: (SizePair & { sha256: string }) | null = null;
  let opencvNote = 'not fetched (smoke run)';
  if (fetchOpenCv) {
    // The npm registry's tarball, cached; the size is of package/dist/opencv.js.
    const dir = path.join(cacheRoot, 'downloads', 'techstark-opencv-js-4.5.2');
    const file = path.join(dir, 'package', 'dist', 'opencv.js');
    try {
      if (!fs.existsSync(file)) {
        fs.mkdirSync(dir, { recursive: true });
        const tgz = execFileSync('npm', ['pack', '@techstark/opencv-js@4.5.2', '--pack-destination', dir, '--silent'], { encoding: 'utf8' }).trim().split('\n').pop()!;
        execFileSync('tar', ['-xzf', path.join(dir, tgz), '-C', dir, 'package/dist/opencv.js']);
      }
      const bytes = fs.readFileSync(file);
      opencvJs = { ...sizes(bytes), sha256: createHash('sha256').update(bytes).digest('hex') };
      opencvNote = '@techstark/opencv-js@4.5.2 package/dist/opencv.js (wasm embedded as base64)';
    } catch (e) {
      opencvNote = `could not fetch @techstark/opencv-js@4.5.2: ${(e as Error).message.split('\n')[0]}`;
    }
  }
  return { coreWasm, coreJs, coreTotal, opencvJs, opencvNote, ratioRaw: opencvJs ? opencvJs.raw / coreTotal.raw : null, ratioGzip: opencvJs ? opencvJs.gzip / coreTotal.gzip : null };
}

/** Ours against three.js PMREM on every scene and size (also `npm run bench -- --only prefilter`). */
export async function comparePrefilters(page: Page, o: BenchOptions, log: (s: string) => void): Promise<PrefilterRow[]> {
  await openLabPage(page);
  const rows: PrefilterRow[] = [];
  for (const scene of o.prefilterScenes) for (const size of o.prefilterSizes) rows.push(await measurePrefilter(page, o, scene, size, log));
  return rows;
}

/** The replay with capture off, on, and on without the drift correction (`npm run bench -- --only replay`). */
export async function compareReplays(page: Page, o: BenchOptions): Promise<{ off: ReplayRow; on: ReplayRow; onDriftOff: ReplayRow; shadow: ShadowPair; phone: ReplayRow; phoneMainSolves: ReplayRow }> {
  const off = await replay(page, o, 'off');
  const on = await replay(page, o, 'hdr');
  const onDriftOff = await replay(page, o, 'hdr', { drift: 'off' });
  const shadow = await compareShadow(page, o);
  const { phone, phoneMainSolves } = await comparePhoneReplays(page, o);
  return { off, on, onDriftOff, shadow, phone, phoneMainSolves };
}

export interface ShadowPair {
  on: ReplayRow;
  off: ReplayRow;
}

/** Capture on, with and without the object's shadow on the floor, neither keeping probes (the same capture options twice). */
async function compareShadow(page: Page, o: BenchOptions): Promise<ShadowPair> {
  return { on: await replay(page, o, 'hdr', { keep: '0' }), off: await replay(page, o, 'hdr', { keep: '0', shadow: 'off' }) };
}

/**
 * The session as a phone's camera gives it (exposures and response from the pixels),
 * capture and drift correction on, with the radiometry solves in the worker (the app's
 * default) and on the main thread (the first version).
 */
async function comparePhoneReplays(page: Page, o: BenchOptions): Promise<{ phone: ReplayRow; phoneMainSolves: ReplayRow }> {
  return { phone: await replay(page, o, 'hdr', { camera: 'phone', solves: 'worker' }), phoneMainSolves: await replay(page, o, 'hdr', { camera: 'phone', solves: 'main' }) };
}

/**
 * The capture-on replay as the app runs it (asynchronous map copies, deferred extraction
 * reads), with synchronous map copies, and with synchronous extraction reads
 * (`npm run bench -- --only copies`).
 */
export async function compareCopies(page: Page, o: BenchOptions): Promise<{ async: ReplayRow; sync: ReplayRow; syncExtraction: ReplayRow }> {
  return { async: await replay(page, o, 'hdr', { readback: 'async' }), sync: await replay(page, o, 'hdr', { readback: 'sync' }), syncExtraction: await replay(page, o, 'hdr', { extraction: 'sync' }) };
}

export async function runBench(page: Page, o: BenchOptions, log: (s: string) => void = console.log): Promise<BenchResult> {
  await openLabPage(page);
  const prefilter = await comparePrefilters(page, o, log);
  const off = await replay(page, o, 'off');
  log(`replay, capture off: ${off.meanFrameMs.toFixed(1)} ms/frame`);
  const on = await replay(page, o, 'hdr');
  log(`replay, capture on: ${on.meanFrameMs.toFixed(1)} ms/frame, longest ${on.longestFrameMs.toFixed(0)} ms`);
  const onDriftOff = await replay(page, o, 'hdr', { drift: 'off' });
  log(`replay, capture on, drift correction off: ${onDriftOff.meanFrameMs.toFixed(1)} ms/frame (on: ${on.meanFrameMs.toFixed(1)} ms/frame, ${on.registered} images registered in the worker, ${on.refused} refused)`);
  const shadow = await compareShadow(page, o);
  log(`replay, capture on, nothing kept: shadow on the floor ${shadow.on.meanFrameMs.toFixed(1)} ms/frame, without it ${shadow.off.meanFrameMs.toFixed(1)} ms/frame`);
  const onSyncReadback = await replay(page, o, 'hdr', { readback: 'sync' });
  log(`replay, capture on, synchronous map copies: longest frame ${onSyncReadback.longestFrameMs.toFixed(0)} ms; map copies at most ${onSyncReadback.longestCopyMs.toFixed(1)} ms of a frame (async: ${on.longestCopyMs.toFixed(1)} ms)`);
  const onSyncExtraction = await replay(page, o, 'hdr', { extraction: 'sync' });
  log(`replay, capture on, synchronous extraction reads: longest of ${onSyncExtraction.extractionFrames} build frames ${onSyncExtraction.longestExtractionFrameMs.toFixed(0)} ms (deferred: ${on.longestExtractionFrameMs.toFixed(0)} ms of ${on.extractionFrames})`);
  const { phone, phoneMainSolves } = await comparePhoneReplays(page, o);
  log(`replay as a phone's camera, capture on: solves in the worker ${phone.meanFrameMs.toFixed(1)} ms/frame (${phone.radiometrySolves} solves, main thread's OpenCV calls ${phone.mainThreadOpenCvCalls}); on the main thread ${phoneMainSolves.meanFrameMs.toFixed(1)} ms/frame (${phoneMainSolves.radiometrySolves} solves, ${phoneMainSolves.mainThreadOpenCvCalls} calls)`);
  const rb = await rebuild(page, o);
  log(`rebuild: ${rb.medianMs.toFixed(0)} ms (${rb.images} images, face ${rb.faceSize}, fill ${rb.fill}); flat ambient fill ${rb.flatFillMedianMs.toFixed(0)} ms`);
  const pmremAtSize = prefilter.find((p) => p.size === rb.faceSize);
  const core = coreBench(o.coreFrames);
  log(`core per-frame: wasm ${core.wasmNsPerFrame.toFixed(0)} ns, native ${core.nativeNsPerFrame.toFixed(0)} ns`);
  const ecc = await eccBench(o.eccRepetitions);
  log(`ECC 128x128: wasm ${ecc.wasmMs.toFixed(2)} ms, native ${ecc.nativeMs.toFixed(2)} ms`);
  const download = downloadSizes(o.download);
  return {
    prefilter,
    replay: { off, on, onDriftOff, shadow, onSyncReadback, onSyncExtraction, phone, phoneMainSolves, meanRatio: on.meanFrameMs / off.meanFrameMs, medianRatio: on.medianFrameMs / off.medianFrameMs },
    rebuild: { ...rb, ratioToPmrem: pmremAtSize ? rb.medianMs / pmremAtSize.pmremMs : null },
    core, ecc, download,
  };
}
