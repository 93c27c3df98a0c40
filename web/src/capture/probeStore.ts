// The probes' radiance maps and what keeps them: one RGBA16F cube per built probe
// (radiance RGB, coverage A, full mip chain for the prefilter), least-recently-used
// order for the memory budget, and CPU copies of built maps (read back after each
// build's dependent work completes) so a lost WebGL context loses no probe.
import { type LayeredTarget, createCubeTarget, disposeTarget, readFaces, uploadCubeFaces } from '../gpu/targets';

export interface ProbeMaps {
  probe: number;
  /** RGBA16F cube map: radiance (RGB), coverage (A). Null until the first build. */
  radiance: LayeredTarget | null;
  builds: number;
  /** The session's frame clock when a frame last fell into this probe. */
  lastUsed: number;
}

export class ProbeStore {
  private readonly maps = new Map<number, ProbeMaps>();
  /** CPU copies of the built radiance maps, for restoreGpu(). */
  private readonly saved = new Map<number, Float32Array[]>();
  /** Keep CPU copies of built maps so a lost WebGL context loses no probe (1.5 MB per probe at face 128). */
  keepCpuCopies = true;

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
    this.saved.set(probe, readFaces(this.gl, m.radiance));
  }

  get savedProbeCount(): number {
    return this.saved.size;
  }

  /** Frees a probe's radiance map and its CPU copy (over the memory budget). */
  dropMap(probe: number): void {
    const m = this.maps.get(probe);
    if (m?.radiance) disposeTarget(this.gl, m.radiance), (m.radiance = null);
    this.saved.delete(probe);
  }

  /**
   * After a lost context: every map made again from its CPU copy (the GPU objects died
   * with the context); returns the probes whose maps came back.
   */
  restoreGpu(gl: WebGL2RenderingContext): number[] {
    this.gl = gl;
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
    for (const m of this.maps.values()) if (m.radiance) disposeTarget(this.gl, m.radiance);
    this.maps.clear();
    this.saved.clear();
  }
}
