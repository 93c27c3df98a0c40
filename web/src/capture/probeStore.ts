// The probes' radiance maps and what keeps them: one RGBA16F cube per built probe
// (radiance RGB, coverage A, full mip chain for the prefilter), least-recently-used
// order for the memory budget, and CPU copies of built maps (read back after each
// build's dependent work completes) so a lost WebGL context loses no built probe: a copy
// still on its way when the context is lost is dropped, so that probe comes back with its
// previous build's map, or unbuilt after its first (its cones refill and it is rebuilt).
// Two ways: 'async' (the default), readPixels into a pixel buffer and a fence, collected by poll(),
// and 'sync', six readPixels on the frame a build's IBL completes (the first version).
// Both wait for the GPU on SwiftShader. The synchronous copy waits for everything queued
// before it: since passes stopped asking the GPU process for their blend state
// (glStateMirror.ts), far more is queued, and it took 951-1216 ms of a frame in two runs
// of `npm run bench -- --only copies`. The asynchronous read comes after the fence has
// passed, so it waits only for what was queued since: 187-284 ms in the same runs. It
// should not wait at all (Chromium serves a read of a fenced READ-usage buffer from a
// shadow copy, see poll()), and in a lab page with 5 s of work queued it took 2.6 ms, but
// a Chromium trace of the app shows all 9 of a replay's reads making a round trip
// (WaitForCmd), with or without the drift correction's reads; why is not known. In the
// lab, pixel buffers fenced and never read make a later read miss the same way.
import { type LayeredTarget, createCubeTarget, disposeTarget, readFaces, uploadCubeFaces } from '../gpu/targets';
import { halvesToFloats } from '../common/half';
import type { ClippedSourcesOfBuild } from './clippedSources';

export interface ProbeMaps {
  probe: number;
  /** RGBA16F cube map: radiance (RGB), coverage (A). Null until the first build. */
  radiance: LayeredTarget | null;
  builds: number;
  /** The last build's clip flags and clipped-source estimates (HDR), null before one. */
  clipped: ClippedSourcesOfBuild | null;
  /** The session's frame clock when a frame last fell into this probe. */
  lastUsed: number;
}

/** How a built map reaches the CPU: 'async' (pixel buffer + fence, ours), 'sync' (readPixels on the frame, the first version). */
export type CpuCopyReadback = 'async' | 'sync';

interface PendingCopy {
  /** The pixel buffer and its fence until the bytes are read (then null). */
  buffer: WebGLBuffer | null;
  fence: WebGLSync | null;
  /** The pixel type read into the buffer: the attachment's own (HALF_FLOAT for RGBA16F) when the implementation offers it. */
  type: number;
  /** The buffer's bytes once read (one getBufferSubData), null before. */
  raw: Uint16Array | Float32Array | null;
  /** The copy as floats, converted one face per frame; faces converted so far. */
  data: Float32Array | null;
  faces: number;
}

export class ProbeStore {
  private readonly maps = new Map<number, ProbeMaps>();
  /** CPU copies of the built radiance maps, for restoreGpu(). */
  private readonly saved = new Map<number, Float32Array[]>();
  /** Copies on their way from the GPU (a newer request for a probe replaces its older one). */
  private readonly pending = new Map<number, PendingCopy>();
  /** CPU copies completed so far (builds and refills): what is kept changes when this does. */
  copiesMade = 0;
  /** Keep CPU copies of built maps so a lost WebGL context loses no probe (1.5 MB per probe at face 128). */
  keepCpuCopies = true;
  private readbackMode: CpuCopyReadback = 'async';
  /** The pixel type asynchronous copies read in (copyReadType), asked when 'async' is chosen and after a restore. */
  private readType: number | null = null;
  /**
   * The longest a copy request or collection took on one frame (ms, wall clock; not the
   * deliberate waits of flushCpuCopies): what the bench compares.
   */
  get longestCopyMs(): number {
    return Math.max(...Object.values(this.longestCopyStepMs));
  }
  /** The same by step (ms): the request (readPixels, both modes), the buffer's read, one face's conversion ('async'). */
  readonly longestCopyStepMs = { request: 0, read: 0, convert: 0 };
  /** Copy steps done on frames so far (a frame with one did copy work: the bench's copy frames). */
  copySteps = 0;

  constructor(
    private gl: WebGL2RenderingContext,
    private readonly faceSize: number,
  ) {}

  get readback(): CpuCopyReadback {
    return this.readbackMode;
  }

  /** Chosen when capture starts (CaptureOptions.cpuCopyReadback), not on a copy's frame: 'async' asks the read type then. */
  set readback(mode: CpuCopyReadback) {
    this.readbackMode = mode;
    if (mode === 'async') this.readType ??= copyReadType(this.gl);
  }

  get(probe: number): ProbeMaps | undefined {
    return this.maps.get(probe);
  }

  /** The probe's entry, made on first use (in the order probes are first seen). */
  entry(probe: number, clock: number): ProbeMaps {
    let m = this.maps.get(probe);
    if (!m) {
      m = { probe, radiance: null, builds: 0, clipped: null, lastUsed: clock };
      this.maps.set(probe, m);
    }
    return m;
  }

  all(): ProbeMaps[] {
    return [...this.maps.values()];
  }

  built(): ProbeMaps[] {
    return this.all().filter((m) => m.radiance !== null);
  }

  /** The probe's radiance cube, allocated on its first build (full mip chain: the GGX prefilter reads it). */
  radianceTarget(probe: number, clock: number): LayeredTarget {
    const m = this.entry(probe, clock);
    m.radiance ??= createCubeTarget(this.gl, this.faceSize, this.gl.RGBA16F, `radiance ${probe}`, Math.log2(this.faceSize) + 1);
    return m.radiance;
  }

  mapBytes(): number {
    let bytes = 0;
    for (const m of this.maps.values()) bytes += m.radiance?.bytes ?? 0;
    return bytes;
  }

  /** Reads the built map back to the CPU (after a build's dependent work, off the hot path). */
  saveCpuCopy(probe: number): void {
    const m = this.maps.get(probe);
    if (!this.keepCpuCopies || !m?.radiance || this.gl.isContextLost()) return;
    const started = performance.now();
    if (this.readback === 'sync') {
      this.saved.set(probe, readFaces(this.gl, m.radiance));
      this.copiesMade++;
      this.noteCopyStep('request', performance.now() - started);
      return;
    }
    const gl = this.gl;
    this.cancelCopy(probe);
    const t = m.radiance;
    const previousRead = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const previousPack = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, t.framebuffers[0]!);
    const type = (this.readType ??= copyReadType(gl));
    const half = type === gl.HALF_FLOAT;
    const faceBytes = t.size * t.size * 4 * (half ? 2 : 4);
    const buffer = gl.createBuffer()!;
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, buffer);
    gl.bufferData(gl.PIXEL_PACK_BUFFER, 6 * faceBytes, gl.STREAM_READ);
    for (let f = 0; f < 6; f++) {
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, t.framebuffers[f]!);
      gl.readPixels(0, 0, t.size, t.size, gl.RGBA, type, f * faceBytes);
    }
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, previousPack);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previousRead);
    const fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0)!;
    gl.flush(); // so the fence can signal without waiting for the next frame's commands
    this.pending.set(probe, { buffer, fence, type, raw: null, data: null, faces: 0 });
    this.noteCopyStep('request', performance.now() - started);
  }

  /**
   * Collects the copies the GPU has finished, one step of one copy per frame: first the
   * whole buffer in one getBufferSubData, then its half floats converted one face per
   * frame. One read, not one per face: once a READ-usage buffer's fence has passed,
   * Chromium can serve a read from a shared-memory shadow without a round trip to the
   * GPU process, but the first read frees the shadow
   * (gpu/command_buffer/client/readback_buffer_shadow_tracker.cc). Read by face, faces
   * 1-5 each waited for all the GPU work queued before them (up to 340-364 ms of a frame,
   * measured before glStateMirror.ts, when the synchronous copy took 47-78 ms).
   */
  poll(): void {
    const gl = this.gl;
    for (const [probe, p] of this.pending) {
      if (p.raw === null && (!p.fence || gl.getSyncParameter(p.fence, gl.SYNC_STATUS) !== gl.SIGNALED)) continue;
      this.collect(probe, p);
      return;
    }
  }

  /** Waits for every copy in flight (tests and the eval, before they lose a context on purpose). */
  flushCpuCopies(): void {
    // A deliberate wait, not a frame's work: not counted in longestCopyMs.
    for (const [probe, p] of [...this.pending]) while (this.pending.has(probe)) this.collect(probe, p, false);
  }

  get pendingCopyCount(): number {
    return this.pending.size;
  }

  /** One step of a copy whose fence has passed: the buffer's read, else one face's conversion. */
  private collect(probe: number, p: PendingCopy, onFrame = true): void {
    const gl = this.gl;
    const started = performance.now();
    const m = this.maps.get(probe);
    const size = m?.radiance?.size ?? this.faceSize;
    const faceFloats = size * size * 4;
    const step = p.raw === null ? 'read' : 'convert';
    if (p.raw === null) {
      p.raw = p.type === gl.HALF_FLOAT ? new Uint16Array(6 * faceFloats) : new Float32Array(6 * faceFloats);
      const previousPack = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, p.buffer);
      gl.getBufferSubData(gl.PIXEL_PACK_BUFFER, 0, p.raw);
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, previousPack);
      this.releaseGl(p); // the bytes are on the CPU now
      if (p.raw instanceof Float32Array) {
        p.data = p.raw; // nothing to convert
        p.faces = 6;
      }
    } else {
      p.data ??= new Float32Array(6 * faceFloats);
      halvesToFloats(p.raw.subarray(p.faces * faceFloats, (p.faces + 1) * faceFloats) as Uint16Array, p.data.subarray(p.faces * faceFloats, (p.faces + 1) * faceFloats));
      p.faces++;
    }
    if (onFrame) this.noteCopyStep(step, performance.now() - started);
    if (p.faces < 6 || !p.data) return;
    const data = p.data;
    this.cancelCopy(probe);
    if (!m?.radiance) return; // dropped meanwhile
    this.saved.set(probe, Array.from({ length: 6 }, (_, f) => data.subarray(f * faceFloats, (f + 1) * faceFloats)));
    this.copiesMade++;
  }

  private noteCopyStep(step: keyof ProbeStore['longestCopyStepMs'], ms: number): void {
    this.copySteps++;
    this.longestCopyStepMs[step] = Math.max(this.longestCopyStepMs[step], ms);
  }

  private cancelCopy(probe: number): void {
    const p = this.pending.get(probe);
    if (!p) return;
    this.releaseGl(p);
    this.pending.delete(probe);
  }

  private releaseGl(p: PendingCopy): void {
    if (p.fence) this.gl.deleteSync(p.fence);
    if (p.buffer) this.gl.deleteBuffer(p.buffer);
    p.fence = null;
    p.buffer = null;
  }


  /** The CPU copies of built maps, with their build counts (what a page reload can keep). */
  savedCopies(): Array<{ probe: number; builds: number; faces: Float32Array[] }> {
    return [...this.saved].map(([probe, faces]) => ({ probe, builds: this.maps.get(probe)?.builds ?? 1, faces }));
  }

  /** A map kept from an earlier page: its entry, GPU cube and CPU copy made from the faces. */
  adoptSaved(probe: number, builds: number, faces: Float32Array[], clock: number): LayeredTarget {
    const m = this.entry(probe, clock);
    m.builds = builds;
    const target = this.radianceTarget(probe, clock);
    uploadCubeFaces(this.gl, target, faces);
    this.saved.set(probe, faces);
    return target;
  }

  get savedProbeCount(): number {
    return this.saved.size;
  }

  /** Frees a probe's radiance map and its CPU copy (over the memory budget). */
  dropMap(probe: number): void {
    const m = this.maps.get(probe);
    if (m?.radiance) disposeTarget(this.gl, m.radiance), (m.radiance = null);
    this.cancelCopy(probe);
    this.saved.delete(probe);
  }

  /**
   * After a lost context: every map made again from its CPU copy (the GPU objects died
   * with the context); returns the probes whose maps came back.
   */
  restoreGpu(gl: WebGL2RenderingContext): number[] {
    this.gl = gl;
    // Copies already read to the CPU are finished (only their conversion was left); the
    // others' buffers and fences died with the old context.
    for (const [probe, p] of [...this.pending]) while (p.raw !== null && this.pending.has(probe)) this.collect(probe, p, false);
    this.pending.clear();
    this.readType = this.readbackMode === 'async' ? copyReadType(gl) : null;
    const restored: number[] = [];
    for (const m of this.maps.values()) {
      m.radiance = null;
      const saved = this.saved.get(m.probe);
      if (!saved) continue;
      m.radiance = createCubeTarget(gl, this.faceSize, gl.RGBA16F, `radiance ${m.probe}`, Math.log2(this.faceSize) + 1);
      uploadCubeFaces(gl, m.radiance, saved);
      restored.push(m.probe);
    }
    return restored;
  }

  /**
   * Keeps the GPU bytes under `budgetBytes`: the least recently used probes lose their
   * kept images first (their built maps stay); radiance maps (and what depends on them,
   * through `dropMap`) go only when no images are left to drop. The probe in use now and
   * those with work in flight keep everything; the favoured ones (that light the object)
   * go last in each round.
   */
  enforceBudget(b: {
    budgetBytes: number;
    totalBytes: () => number;
    releaseImages: (probe: number) => void;
    dropMap: (probe: number) => void;
    keepImages: ReadonlySet<number>;
    keepMap: ReadonlySet<number>;
    favour?: ReadonlySet<number>;
  }): void {
    if (b.totalBytes() <= b.budgetBytes) return;
    const byUse = this.all().sort((x, y) => x.lastUsed - y.lastUsed);
    const current = byUse[byUse.length - 1]?.probe;
    const favoured = (m: ProbeMaps) => (b.favour?.has(m.probe) ? 1 : 0);
    const byAge = byUse.sort((x, y) => favoured(x) - favoured(y) || x.lastUsed - y.lastUsed);
    for (const m of byAge) {
      if (b.totalBytes() <= b.budgetBytes) return;
      if (m.probe === current || b.keepImages.has(m.probe)) continue;
      b.releaseImages(m.probe);
    }
    for (const m of byAge) {
      if (b.totalBytes() <= b.budgetBytes) return;
      if (m.probe === current || b.keepMap.has(m.probe)) continue;
      b.dropMap(m.probe);
    }
  }

  dispose(): void {
    for (const probe of [...this.pending.keys()]) this.cancelCopy(probe);
    for (const m of this.maps.values()) if (m.radiance) disposeTarget(this.gl, m.radiance);
    this.maps.clear();
    this.saved.clear();
  }
}

/**
 * The type a copy reads an RGBA16F map in: the attachment's own (HALF_FLOAT: half the
 * bytes, and no half-to-float conversion for the driver to do before the copy can
 * complete) where the implementation offers it, else FLOAT. Asked when 'async' is
 * chosen and after a restore, on a scratch 1x1 target: the query is synchronous, and
 * asked on the frame of a copy (as the first version did) it waited for all the GPU work
 * queued before it, a whole build's on SwiftShader.
 */
function copyReadType(gl: WebGL2RenderingContext): number {
  const texture = gl.createTexture();
  const framebuffer = gl.createFramebuffer();
  const previousTexture = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
  const previousRead = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA16F, 1, 1);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, framebuffer);
  gl.framebufferTexture2D(gl.READ_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
  const half = gl.getParameter(gl.IMPLEMENTATION_COLOR_READ_FORMAT) === gl.RGBA && gl.getParameter(gl.IMPLEMENTATION_COLOR_READ_TYPE) === gl.HALF_FLOAT;
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previousRead);
  gl.bindTexture(gl.TEXTURE_2D, previousTexture);
  gl.deleteFramebuffer(framebuffer);
  gl.deleteTexture(texture);
  return half ? gl.HALF_FLOAT : gl.FLOAT;
}
