// Per-frame capture (thesis 4.3-4.5): the core decides, this stores and projects.
//   every frame -> core scheduler (probe, cone, keep?, replaced?, build due?)
//   hdr: a kept frame is stored on the GPU (ImageStore); a due build accumulates the
//        probe's kept images (Robertson weights, f^-1, exposure), then extracts
//        radiance with ambient fill into the probe's RGBA16F cube map.
//   sdr: (the thesis's baseline, 4.4) every frame inside a probe's capture radius is
//        projected into its SDR target as it comes, first value wins; builds extract it.
// Builds run a few images per frame (buildImagesPerFrame) so rendering never stalls.
//
// Memory per probe at face size 128: radiance cube RGBA16F with mips 1.05 MB, its
// prefiltered specular cube (6 levels) 1.05 MB and SH9 (+ its SDR target 0.79 MB in
// sdr mode); up to 162 kept images of 320x240 RGBA8, 49.8 MB. Shared
// scratch for the build in progress: RGBA32F accumulation 1.57 MB + RGBA32F falloff and
// per-channel weights 1.57 MB. Over the budget, the least recently used probe loses its kept images first
// (its built map stays); radiance maps go only when no images are left to drop.
import { CoreScheduler, type FrameDecision, type SchedulerFrame } from '../core/captureScheduler';
import type { LumicapCoreModule, SchedulerConfig } from '../core/lumicap_core';
import { ExtractRadiancePass } from '../gpu/passes/extractRadiance';
import { ProjectAccumulatePass } from '../gpu/passes/projectAccumulate';
import { ProjectSdrPass } from '../gpu/passes/projectSdr';
import { type LayeredTarget, createCubeTarget, createFaceArray, disposeTarget, readFace } from '../gpu/targets';
import type { Frame, SourceCapabilities } from '../sources/frame';
import type { CameraResponse } from '../sources/sessionSchema';
import { type IblJob, IblProcessor, type ProbeLighting } from '../ibl/iblProcessor';
import { ImageStore, type StoredImage } from './imageStore';
import { createInverseResponseTexture } from './inverseResponseTexture';

export type CaptureMode = 'hdr' | 'sdr';

export interface CaptureOptions {
  mode: CaptureMode;
  faceSize: number;
  imageMaxWidth: number;
  memoryBudgetBytes: number;
  /** Width of the linear border ramp of each image, as a fraction of its shorter side. */
  falloffFraction: number;
  /** Multiply Robertson weights by the border ramp (ours) or only use it for coverage (thesis listing 4.2). */
  falloffInWeights: boolean;
  /** Divide each channel by its own weight sum (Robertson; ours) or by the channel mean (thesis eq. 4.6). */
  perChannelWeights: boolean;
  /** Clipped (255) or black (0) values get almost no weight (ours) or the plain Robertson weight (thesis). */
  distrustClipped: boolean;
  /** Coverage (the blend towards ambient) = clamp(gain x summed falloff): 1 is the thesis, ours 4. */
  coverageGain: number;
  buildImagesPerFrame: number;
  scheduler: Partial<SchedulerConfig>;
}

export const DEFAULT_CAPTURE: CaptureOptions = {
  mode: 'hdr',
  faceSize: 128,
  imageMaxWidth: 320,
  memoryBudgetBytes: 256 * 1024 * 1024,
  falloffFraction: 0.1,
  falloffInWeights: true,
  perChannelWeights: true,
  distrustClipped: true,
  coverageGain: 4,
  buildImagesPerFrame: 24,
  scheduler: {},
};

/** The thesis's HDR method as written (4.5.2-4.5.3), selectable for comparison. */
export const THESIS_HDR: Partial<CaptureOptions> = { falloffInWeights: false, perChannelWeights: false, distrustClipped: false, coverageGain: 1 };

export interface ProbeMaps {
  probe: number;
  /** RGBA16F cube map: radiance (RGB), coverage (A). Null until the first build. */
  radiance: LayeredTarget | null;
  sdr: LayeredTarget | null;
  builds: number;
  lastUsed: number;
  /** Ambient colour of the last build. */
  ambient: [number, number, number] | null;
  /** Split-sum lighting (specular cube, SH9) from the latest build. */
  lighting: ProbeLighting | null;
}

interface BuildJob {
  probe: number;
  images: StoredImage[];
  next: number;
}

export class CaptureEngine {
  readonly options: CaptureOptions;
  readonly scheduler: CoreScheduler;
  // GPU resources: made again by restoreGpu() after a lost WebGL context.
  images: ImageStore;
  private readonly maps = new Map<number, ProbeMaps>();
  private accumulate!: ProjectAccumulatePass;
  private sdrPass!: ProjectSdrPass;
  private extract!: ExtractRadiancePass;
  private inverseResponse!: WebGLTexture;
  ibl!: IblProcessor;
  /** CPU copies of the built radiance maps (read back after each build), for restoreGpu(). */
  private readonly savedMaps = new Map<number, { faces: Float32Array[]; ambient: [number, number, number] | null }>();
  /** Keep CPU copies of built maps so a lost WebGL context loses no probe (1.5 MB per probe at face 128). */
  keepCpuCopies = true;
  private readonly schedulerFrame: SchedulerFrame = {
    timestampSeconds: 0, imageId: 0, position: [0, 0, 0], orientation: [0, 0, 0, 1],
    intrinsics: { fx: 1, fy: 1, cx: 0, cy: 0, width: 1, height: 1 }, exposure: { seconds: 0, iso: 0, source: 'unknown' }, canSetExposure: false,
  };
  private job: BuildJob | null = null;
  /** IBL processing of the last build, run a face at a time over the next frames. */
  private iblJob: { probe: number; job: IblJob } | null = null;
  private clock = 0;
  /** Builds finished, in order, for the UI and tests. milliseconds: CPU time from the
   * build's start to its extraction being submitted (GPU time is measured by the bench). */
  readonly completedBuilds: Array<{ probe: number; images: number; milliseconds: number }> = [];
  private jobStarted = 0;

  constructor(
    private gl: WebGL2RenderingContext,
    core: LumicapCoreModule,
    private readonly response: CameraResponse | null,
    options: Partial<CaptureOptions> = {},
  ) {
    this.options = { ...DEFAULT_CAPTURE, ...options };
    if (this.options.faceSize < 32 || this.options.faceSize > 512) throw new Error(`face size ${this.options.faceSize} is outside 32..512`);
    this.scheduler = new CoreScheduler(core, this.options.scheduler);
    this.images = new ImageStore(gl, this.options.imageMaxWidth);
    this.createPasses();
  }

  private createPasses(): void {
    const gl = this.gl;
    const n = this.options.faceSize;
    this.accumulate = new ProjectAccumulatePass(gl, createFaceArray(gl, n, gl.RGBA32F, 'accumulation'), createFaceArray(gl, n, gl.RGBA32F, 'falloff and weights'));
    this.sdrPass = new ProjectSdrPass(gl);
    this.extract = new ExtractRadiancePass(gl);
    this.inverseResponse = createInverseResponseTexture(gl, this.response);
    this.ibl = new IblProcessor(gl);
  }

  /**
   * After a lost WebGL context is restored: every GPU resource is made again, and each
   * built probe's map comes back from its CPU copy (IBL recomputed). The core's state is
   * in wasm memory and survives; the kept images were GPU textures and are gone, so a
   * probe rebuilds only from images kept from now on (startBuild refuses to replace a
   * map with one from fewer images). A build or IBL job in flight starts over.
   */
  restoreGpu(gl: WebGL2RenderingContext = this.gl): void {
    this.gl = gl;
    this.job = null;
    this.iblJob = null;
    this.images = new ImageStore(gl, this.options.imageMaxWidth);
    this.createPasses();
    for (const m of this.maps.values()) {
      m.radiance = null;
      m.sdr = null;
      m.lighting = null;
      const saved = this.savedMaps.get(m.probe);
      if (!saved) continue;
      const n = this.options.faceSize;
      m.radiance = createCubeTarget(gl, n, gl.RGBA16F, `radiance ${m.probe}`, Math.log2(n) + 1);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, m.radiance.texture);
      for (let f = 0; f < 6; f++) gl.texSubImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, 0, 0, n, n, gl.RGBA, gl.FLOAT, saved.faces[f]!);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
      m.ambient = saved.ambient;
      m.lighting = this.ibl.process(m.radiance, null);
    }
  }

  /** Probes whose map can come back after a lost context. */
  get savedProbeCount(): number {
    return this.savedMaps.size;
  }

  get buildInProgress(): number | null {
    return this.job?.probe ?? null;
  }

  probeMaps(probe: number): ProbeMaps | undefined {
    return this.maps.get(probe);
  }

  builtProbes(): ProbeMaps[] {
    return [...this.maps.values()].filter((m) => m.radiance !== null);
  }

  private mapsOf(probe: number): ProbeMaps {
    let m = this.maps.get(probe);
    if (!m) {
      m = { probe, radiance: null, sdr: null, builds: 0, lastUsed: this.clock, ambient: null, lighting: null };
      this.maps.set(probe, m);
    }
    return m;
  }

  /** One frame through the core and the GPU capture; also advances a build in progress. */
  onFrame(frame: Frame, capabilities: SourceCapabilities): FrameDecision {
    this.clock++;
    const s = this.schedulerFrame;
    s.timestampSeconds = frame.timestampSeconds;
    s.imageId = frame.index;
    s.position = frame.worldFromCamera.position;
    s.orientation = frame.worldFromCamera.orientation;
    s.intrinsics = frame.intrinsics;
    s.exposure = frame.exposure;
    s.canSetExposure = capabilities.canSetExposure;
    const d = this.scheduler.onFrame(s);
    if (d.status !== 0) return d;
    if (d.probe >= 0) this.mapsOf(d.probe).lastUsed = this.clock;
    if (d.replacedImageId >= 0) this.images.release(d.replacedImageId);
    if (this.options.mode === 'hdr') {
      if (d.keep) this.images.store(frame, frame.index, d.probe, d.cone);
    } else if (d.inRadius) {
      const m = this.mapsOf(d.probe);
      // New WebGL textures start zeroed: alpha 0 marks every texel as not yet written.
      m.sdr ??= createFaceArray(this.gl, this.options.faceSize, this.gl.RGBA16F, `sdr ${d.probe}`);
      const image = this.images.store(frame, -1, d.probe, -1);
      this.sdrPass.project(m.sdr, image, this.inverseResponse);
      this.images.release(-1);
    }
    this.enforceBudget();
    this.advanceBuild();
    return d;
  }

  /** Runs the next due build a few images at a time; returns true when one finished now. */
  advanceBuild(imageBudget = this.options.buildImagesPerFrame): boolean {
    if (this.iblJob) {
      // One prefilter face per frame until the last build's lighting is complete.
      if (this.ibl.step(this.iblJob.job)) this.completeIbl();
      return false;
    }
    if (!this.job) {
      const next = this.scheduler.pendingBuilds()[0];
      if (next === undefined) return false;
      if (!this.startBuild(next)) return false;
    }
    const job = this.job!;
    if (this.options.mode === 'hdr') {
      const falloffPixels = (img: StoredImage) => Math.max(1, this.options.falloffFraction * Math.min(img.intrinsics.width, img.intrinsics.height));
      for (let n = 0; n < imageBudget && job.next < job.images.length; n++, job.next++) {
        const img = job.images[job.next]!;
        this.accumulate.accumulate(img, this.inverseResponse, { falloffPixels: falloffPixels(img), falloffInWeights: this.options.falloffInWeights, distrustClipped: this.options.distrustClipped });
      }
      if (job.next < job.images.length) return false;
    }
    this.finishBuild(job);
    return true;
  }

  /** Builds a probe completely, now, IBL included (tests, eval, the debug view). */
  buildNow(probe: number): void {
    this.finishIbl();
    if (this.job && this.job.probe !== probe) this.advanceBuild(Number.MAX_SAFE_INTEGER);
    if (!this.job && !this.startBuild(probe)) return;
    this.advanceBuild(Number.MAX_SAFE_INTEGER);
    this.finishIbl();
  }

  /** Runs every due build and its IBL to completion now (end of a session, eval). */
  finishPendingWork(): void {
    this.finishIbl();
    for (let guard = 0; guard < 10000 && (this.job || this.scheduler.pendingBuilds().length > 0); guard++) {
      this.advanceBuild(Number.MAX_SAFE_INTEGER); // a refused build leaves the pending list too
      this.finishIbl();
    }
    this.finishIbl();
  }

  private finishIbl(): void {
    while (this.iblJob && !this.ibl.step(this.iblJob.job)) {
      /* the rest now */
    }
    this.completeIbl();
  }

  private completeIbl(): void {
    if (!this.iblJob) return;
    const m = this.mapsOf(this.iblJob.probe);
    m.lighting = this.iblJob.job.lighting;
    if (this.keepCpuCopies && m.radiance && !this.gl.isContextLost()) {
      this.savedMaps.set(m.probe, { faces: [0, 1, 2, 3, 4, 5].map((f) => readFace(this.gl, m.radiance!, f)), ambient: m.ambient });
    }
    this.iblJob = null;
    this.enforceBudget(); // the new lighting counts now
  }

  /** Starts a build; false when it must not run (its images were dropped over budget). */
  private startBuild(probe: number): boolean {
    this.jobStarted = performance.now();
    const plan = this.scheduler.buildPlan(probe);
    const images = plan.map((p) => this.images.get(p.imageId)).filter((img): img is StoredImage => img !== undefined);
    if (this.options.mode === 'hdr' && images.length < plan.length && this.maps.get(probe)?.radiance) {
      // Rebuilding from what is left would throw away data the built map holds: keep it.
      this.scheduler.markBuilt(probe);
      return false;
    }
    this.job = { probe, images, next: 0 };
    if (this.options.mode === 'hdr') this.accumulate.clear();
    return true;
  }

  private finishBuild(job: BuildJob): void {
    const m = this.mapsOf(job.probe);
    // Full mip chain: the GGX prefilter reads it (filtered importance sampling).
    m.radiance ??= createCubeTarget(this.gl, this.options.faceSize, this.gl.RGBA16F, `radiance ${job.probe}`, Math.log2(this.options.faceSize) + 1);
    if (this.options.mode === 'hdr') this.extract.run('hdr', this.accumulate.accumulation, this.accumulate.falloff, m.radiance, { perChannel: this.options.perChannelWeights, coverageGain: this.options.coverageGain });
    else if (m.sdr) this.extract.run('sdr', m.sdr, null, m.radiance, { coverageGain: this.options.coverageGain });
    // A rebuild refreshes the probe's lighting in place; a first build publishes it
    // only when complete (completeIbl), so no one samples unfilled levels.
    this.iblJob = { probe: m.probe, job: this.ibl.start(m.radiance, m.lighting) };
    m.builds++;
    this.scheduler.markBuilt(job.probe);
    this.completedBuilds.push({ probe: job.probe, images: job.images.length, milliseconds: performance.now() - this.jobStarted });
    this.job = null;
    this.enforceBudget(); // a first build allocates the probe's map
  }

  /** The ambient colour of the last build (reads back 6 texels). */
  lastAmbient(): [number, number, number] {
    return this.extract.readAmbient();
  }

  memoryBytes(): { images: number; maps: number } {
    let maps = 0;
    for (const m of this.maps.values()) maps += (m.radiance?.bytes ?? 0) + (m.sdr?.bytes ?? 0) + (m.lighting?.bytes ?? 0);
    return { images: this.images.bytes, maps };
  }

  private enforceBudget(): void {
    const budget = this.options.memoryBudgetBytes;
    const total = () => this.images.bytes + this.memoryBytes().maps;
    if (total() <= budget) return;
    const byAge = [...this.maps.values()].sort((a, b) => a.lastUsed - b.lastUsed);
    const current = byAge[byAge.length - 1]?.probe;
    for (const m of byAge) {
      if (total() <= budget) return;
      if (m.probe === current || m.probe === this.job?.probe) continue;
      this.images.releaseProbe(m.probe);
    }
    for (const m of byAge) {
      if (total() <= budget) return;
      if (m.probe === current || m.probe === this.job?.probe || m.probe === this.iblJob?.probe) continue;
      if (m.sdr) disposeTarget(this.gl, m.sdr), (m.sdr = null);
      if (m.radiance) disposeTarget(this.gl, m.radiance), (m.radiance = null), this.savedMaps.delete(m.probe);
      if (m.lighting) this.ibl.release(m.lighting), (m.lighting = null);
    }
  }

  dispose(): void {
    this.scheduler.dispose();
    this.images.dispose();
    for (const m of this.maps.values()) {
      if (m.radiance) disposeTarget(this.gl, m.radiance);
      if (m.sdr) disposeTarget(this.gl, m.sdr);
      if (m.lighting) this.ibl.release(m.lighting);
    }
    this.ibl.dispose();
    disposeTarget(this.gl, this.accumulate.accumulation);
    disposeTarget(this.gl, this.accumulate.falloff);
    this.accumulate.dispose();
    this.sdrPass.dispose();
    this.extract.dispose();
    this.gl.deleteTexture(this.inverseResponse);
  }
}
