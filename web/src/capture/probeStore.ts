// The probes' radiance maps and what keeps them: one RGBA16F cube per built probe
// (radiance RGB, coverage A, full mip chain for the prefilter), least-recently-used
// order for the memory budget, and CPU copies of built maps (read back after each
// build's dependent work completes) so a lost WebGL context loses no probe. The copy is
// asynchronous: readPixels into a pixel buffer and a fence, collected by poll() on a
// later frame once the GPU has written it (six synchronous readPixels, 1.5 MB at face
// 128, stalled the frame that completed a build).
import { type LayeredTarget, createCubeTarget, disposeTarget, readFaces, uploadCubeFaces } from '../gpu/targets';

export interface ProbeMaps {
  probe: number;
  /** RGBA16F cube map: radiance (RGB), coverage (A). Null until the first build. */
  radiance: LayeredTarget | null;
  builds: number;
  /** The session's frame clock when a frame last fell into this probe. */
  lastUsed: number;
}

/** How a built map reaches the CPU: 'async' (pixel buffer + fence, ours), 'sync' (readPixels on the frame, the first version). */
export type CpuCopyReadback = 'async' | 'sync';

interface PendingCopy {
  buffer: WebGLBuffer;
  fence: WebGLSync;
}

export class ProbeStore {
  private readonly maps = new Map<number, ProbeMaps>();
  /** CPU copies of the built radiance maps, for restoreGpu(). */
  private readonly saved = new Map<number, Float32Array[]>();
  /** Copies on their way from the GPU (a newer request for a probe replaces its older one). */
  private readonly pending = new Map<number, PendingCopy>();
  /** Keep CPU copies of built maps so a lost WebGL context loses no probe (1.5 MB per probe at face 128). */
  keepCpuCopies = true;
  readback: CpuCopyReadback = 'async';

  constructor(
    private gl: WebGL2RenderingContext,
    private readonly faceSize: number,
  ) {}

  get(probe: number): ProbeMaps | undefined {
    return this.maps.get(probe);
  }

  /** The probe's entry, made on first use (in the order probes are first seen). */
  entry(probe: number, clock: number): ProbeMaps {
    let m = this.maps.get(probe);
    if (!m) {
      m = { probe, radiance: null, builds: 0, lastUsed: clock };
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
    if (this.readback === 'sync') {
      this.saved.set(probe, readFaces(this.gl, m.radiance));
      return;
    }
    const gl = this.gl;
    this.cancelCopy(probe);
    const t = m.radiance;
    const faceBytes = t.size * t.size * 16;
    const buffer = gl.createBuffer()!;
    const previousRead = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const previousPack = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, buffer);
    gl.bufferData(gl.PIXEL_PACK_BUFFER, 6 * faceBytes, gl.STREAM_READ);
    for (let f = 0; f < 6; f++) {
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, t.framebuffers[f]!);
      gl.readPixels(0, 0, t.size, t.size, gl.RGBA, gl.FLOAT, f * faceBytes);
    }
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, previousPack);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, previousRead);
    const fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0)!;
    gl.flush(); // so the fence can signal without waiting for the next frame's commands
    this.pending.set(probe, { buffer, fence });
  }

  /** Collects the copies the GPU has finished (once per frame; never waits). */
  poll(): void {
    const gl = this.gl;
    for (const [probe, p] of this.pending) {
      if (gl.getSyncParameter(p.fence, gl.SYNC_STATUS) !== gl.SIGNALED) continue;
      this.collect(probe, p);
    }
  }

  /** Waits for every copy in flight (tests and the eval, before they lose a context on purpose). */
  flushCpuCopies(): void {
    for (const [probe, p] of this.pending) this.collect(probe, p);
  }

  get pendingCopyCount(): number {
    return this.pending.size;
  }

  private collect(probe: number, p: PendingCopy): void {
    const gl = this.gl;
    const m = this.maps.get(probe);
    const size = m?.radiance?.size ?? this.faceSize;
    const data = new Float32Array(6 * size * size * 4);
    const previousPack = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, p.buffer);
    gl.getBufferSubData(gl.PIXEL_PACK_BUFFER, 0, data);
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, previousPack);
    this.cancelCopy(probe);
    if (!m?.radiance) return; // dropped meanwhile
    this.saved.set(probe, Array.from({ length: 6 }, (_, f) => data.subarray(f * size * size * 4, (f + 1) * size * size * 4)));
  }

  private cancelCopy(probe: number): void {
    const p = this.pending.get(probe);
    if (!p) return;
    this.gl.deleteSync(p.fence);
    this.gl.deleteBuffer(p.buffer);
    this.pending.delete(probe);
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
    this.pending.clear(); // their buffers and fences died with the old context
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
