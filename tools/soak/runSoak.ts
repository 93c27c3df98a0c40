// The soak (npm run soak, and a one-minute run in npm test): the app page replays long
// synthetic walks with capture on, one after another, under a small memory budget so
// probes are built, rebuilt and evicted all the time. Every `sampleSeconds` it samples
// the JS heap (after a forced garbage collection), the wasm heap, the GPU bytes by the
// capture budget's own accounting, and the live WebGL objects (counted by wrapping the
// context's create and delete calls before the page loads). Growth is measured after a
// warm-up, when the budget is full and every pool has reached its working size.
import type { CDPSession, Page } from '@playwright/test';
import type { AppSnapshot, LumicapPageApi, MemorySnapshot } from '../../web/src/app/automation';

declare global {
  interface Window {
    lumicap?: LumicapPageApi;
    __glLive?: Record<string, number>;
  }
}

export interface SoakOptions {
  minutes: number;
  sampleSeconds: number;
  /** Share of the run that is warm-up (not judged). */
  warmupFraction: number;
  /** MB for kept images and maps: small, so eviction runs all the time. */
  budgetMb: number;
  /** The synthetic session of seed k (each long; the next seed starts when one ends). */
  query: (seed: number) => string;
}

export const FULL_SOAK: SoakOptions = {
  minutes: 30,
  sampleSeconds: 30,
  warmupFraction: 0.25,
  budgetMb: 32,
  query: (seed) => `synthetic=lebombo_1k.hdr&seed=${seed}&duration=3600&width=320&height=240&trajectory=procedural`,
};
export const SMOKE_SOAK: SoakOptions = { ...FULL_SOAK, minutes: 1, sampleSeconds: 10, budgetMb: 8, query: (seed) => `synthetic=lebombo_1k.hdr&seed=${seed}&duration=120&width=160&height=120&trajectory=procedural` };

export interface SoakSample {
  seconds: number;
  framesShown: number;
  sessions: number;
  builds: number;
  probes: number;
  keptImages: number;
  jsHeapBytes: number;
  wasmHeapBytes: number;
  gpuImageBytes: number;
  gpuMapBytes: number;
  evictedImages: number;
  evictedMaps: number;
  glObjects: Record<string, number>;
  glObjectsTotal: number;
}

export interface SoakGrowth {
  metric: string;
  /** Means over the first and the last third of the samples after warm-up (the
   * budget's working set and pools fluctuate from build to build: single samples are noise). */
  afterWarmup: number;
  atEnd: number;
  /** (atEnd - afterWarmup) / afterWarmup. */
  growth: number;
  /** Largest value of the last third against the largest of the first: a peak that keeps rising is a leak. */
  peakGrowth: number;
  /** Least-squares slope after warm-up, per minute. */
  slopePerMinute: number;
}

export interface SoakResult {
  options: Omit<SoakOptions, 'query'> & { query: string };
  samples: SoakSample[];
  growth: SoakGrowth[];
  pageErrors: string[];
}

/** Before the page loads: counts live WebGL objects per kind (created minus deleted). */
export async function installGlObjectCounter(page: Page): Promise<void> {
  await page.addInitScript(() => {
    const live: Record<string, number> = {};
    const P = WebGL2RenderingContext.prototype as unknown as Record<string, (...a: unknown[]) => unknown>;
    const pairs = [['createTexture', 'deleteTexture'], ['createBuffer', 'deleteBuffer'], ['createFramebuffer', 'deleteFramebuffer'], ['createRenderbuffer', 'deleteRenderbuffer'], ['createProgram', 'deleteProgram'], ['createShader', 'deleteShader'], ['createVertexArray', 'deleteVertexArray'], ['createQuery', 'deleteQuery'], ['fenceSync', 'deleteSync'], ['createSampler', 'deleteSampler']];
    for (const [create, remove] of pairs) {
      const kind = create!.replace(/^(create|fence)/, '');
      live[kind] = 0;
      const made = P[create!]!;
      const gone = P[remove!]!;
      const alive = new WeakSet<object>();
      P[create!] = function (this: unknown, ...a: unknown[]) {
        const o = made.apply(this, a);
        if (o && typeof o === 'object') alive.add(o), live[kind]!++;
        return o;
      };
      P[remove!] = function (this: unknown, o: unknown) {
        if (o && typeof o === 'object' && alive.delete(o)) live[kind]!--;
        return gone.call(this, o);
      };
    }
    window.__glLive = live;
  });
}

async function jsHeapBytes(cdp: CDPSession): Promise<number> {
  await cdp.send('HeapProfiler.collectGarbage');
  const { metrics } = await cdp.send('Performance.getMetrics');
  return metrics.find((m) => m.name === 'JSHeapUsedSize')?.value ?? NaN;
}

export function growthOf(metric: string, samples: SoakSample[], value: (s: SoakSample) => number): SoakGrowth {
  const mean = (xs: SoakSample[]) => xs.reduce((a, s) => a + value(s), 0) / xs.length;
  const peak = (xs: SoakSample[]) => Math.max(...xs.map(value));
  const third = Math.max(1, Math.floor(samples.length / 3));
  const first = samples.slice(0, third);
  const last = samples.slice(-third);
  const afterWarmup = mean(first);
  const atEnd = mean(last);
  const ratio = (a: number, b: number) => (b > 0 ? (a - b) / b : a === 0 ? 0 : Infinity);
  const t = samples.map((s) => s.seconds / 60);
  const y = samples.map(value);
  const tm = t.reduce((a, b) => a + b, 0) / t.length;
  const ym = y.reduce((a, b) => a + b, 0) / y.length;
  const sxx = t.reduce((a, ti) => a + (ti - tm) ** 2, 0);
  const slope = sxx > 0 ? t.reduce((a, ti, i) => a + (ti - tm) * (y[i]! - ym), 0) / sxx : 0;
  return { metric, afterWarmup, atEnd, growth: ratio(atEnd, afterWarmup), peakGrowth: ratio(peak(last), peak(first)), slopePerMinute: slope };
}

/** `page` has the GL counter installed and shows the app page (`/?autoplay=0&budget=...`). */
export async function runSoak(page: Page, options: SoakOptions, log: (s: string) => void): Promise<SoakResult> {
  const pageErrors: string[] = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable');
  let seed = 1;
  let sessions = 1;
  const open = (k: number) => page.evaluate((q) => window.lumicap!.open(q, { speed: 'max' }), options.query(k));
  await open(seed);
  const t0 = Date.now();
  const samples: SoakSample[] = [];
  let nextSample = 0;
  while ((Date.now() - t0) / 1000 < options.minutes * 60) {
    const s = await page.evaluate(() => ({ state: window.lumicap!.state(), memory: window.lumicap!.memory(), gl: { ...window.__glLive! } }) as { state: AppSnapshot; memory: MemorySnapshot; gl: Record<string, number> });
    if (s.state.source && !s.state.source.playing && s.state.source.position >= s.state.source.frameCount - 1) {
      await open(++seed);
      sessions++;
      continue;
    }
    const seconds = (Date.now() - t0) / 1000;
    if (seconds >= nextSample) {
      const sample: SoakSample = {
        seconds,
        framesShown: s.state.framesShown,
        sessions,
        builds: s.state.capture?.builds.length ?? 0,
        probes: s.state.capture?.probeCount ?? 0,
        keptImages: s.state.capture?.keptImages ?? 0,
        jsHeapBytes: await jsHeapBytes(cdp),
        wasmHeapBytes: s.memory.wasmHeapBytes,
        gpuImageBytes: s.memory.captureBytes?.images ?? 0,
        gpuMapBytes: s.memory.captureBytes?.maps ?? 0,
        evictedImages: s.memory.evictions?.images ?? 0,
        evictedMaps: s.memory.evictions?.maps ?? 0,
        glObjects: s.gl,
        glObjectsTotal: Object.values(s.gl).reduce((a, b) => a + b, 0),
      };
      samples.push(sample);
      const mb = (b: number) => (b / 2 ** 20).toFixed(1);
      log(`${seconds.toFixed(0).padStart(5)} s  frames ${sample.framesShown}  session ${sessions}  builds ${sample.builds}  probes ${sample.probes}  images ${sample.keptImages}  JS ${mb(sample.jsHeapBytes)} MB  wasm ${mb(sample.wasmHeapBytes)} MB  GPU ${mb(sample.gpuImageBytes)} + ${mb(sample.gpuMapBytes)} MB  evicted ${sample.evictedImages}/${sample.evictedMaps}  GL objects ${sample.glObjectsTotal}`);
      nextSample += options.sampleSeconds;
    }
    await page.waitForTimeout(1000);
  }
  return { options: { ...options, query: options.query(1) }, samples, growth: soakGrowth(samples, options), pageErrors };
}

/** Growth after warm-up of each sampled quantity. */
export function soakGrowth(samples: SoakSample[], options: Pick<SoakOptions, 'warmupFraction' | 'minutes'>): SoakGrowth[] {
  const judged = samples.filter((s) => s.seconds >= options.warmupFraction * options.minutes * 60);
  return [
    growthOf('JS heap (bytes, after GC)', judged, (s) => s.jsHeapBytes),
    growthOf('wasm heap (bytes)', judged, (s) => s.wasmHeapBytes),
    growthOf('GPU bytes, images + maps (budget accounting)', judged, (s) => s.gpuImageBytes + s.gpuMapBytes),
    growthOf('live WebGL objects', judged, (s) => s.glObjectsTotal),
  ];
}

export function soakLines(r: SoakResult): string[] {
  const lines = [`soak: ${r.options.minutes} min, ${r.samples.length} samples, warm-up ${(r.options.warmupFraction * 100).toFixed(0)}%, budget ${r.options.budgetMb} MB, ${r.samples.at(-1)?.sessions ?? 0} sessions, ${r.samples.at(-1)?.framesShown ?? 0} frames, ${r.samples.at(-1)?.builds ?? 0} builds, evicted ${r.samples.at(-1)?.evictedImages ?? 0} image sets / ${r.samples.at(-1)?.evictedMaps ?? 0} maps`];
  lines.push('| metric | mean, first third after warm-up | mean, last third | growth of the mean | growth of the peak | slope per minute |', '|---|---:|---:|---:|---:|---:|');
  for (const g of r.growth) lines.push(`| ${g.metric} | ${g.afterWarmup.toFixed(0)} | ${g.atEnd.toFixed(0)} | ${(g.growth * 100).toFixed(2)}% | ${(g.peakGrowth * 100).toFixed(2)}% | ${g.slopePerMinute.toFixed(1)} |`);
  if (r.pageErrors.length) lines.push(`page errors: ${r.pageErrors.join('; ')}`);
  return lines;
}
