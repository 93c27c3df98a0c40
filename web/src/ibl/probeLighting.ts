// The split-sum lighting of every captured probe of a session (specular cube, SH9,
// irradiance cube), made by the context's IblProcessor after each build. The capture
// session's build queue drives it (it is the session's PostBuildWork): a build starts
// the IBL job, which runs one prefilter face per frame; a first build publishes its
// lighting only when complete, so nobody samples unfilled levels, while a rebuild
// refreshes the published lighting in place.
import type { ProbeDependents } from '../capture/captureSession';
import type { LayeredTarget } from '../gpu/targets';
import type { IblJob, IblProcessor, ProbeLighting } from './iblProcessor';

export class ProbeLightingSet implements ProbeDependents {
  private readonly published = new Map<number, ProbeLighting>();
  private job: { probe: number; job: IblJob } | null = null;
  /** Told each time a probe's lighting is published or refreshed (a rebuild's IBL done, a restore). */
  onPublished: ((probe: number) => void) | null = null;

  constructor(private ibl: IblProcessor) {}

  /** The published lighting of a probe, if it has any. */
  lightingOf(probe: number): ProbeLighting | null {
    return this.published.get(probe) ?? null;
  }

  /** Probes with published lighting, in the order they got it. */
  litProbes(): number[] {
    return [...this.published.keys()];
  }

  get inFlight(): number | null {
    return this.job?.probe ?? null;
  }

  start(probe: number, radiance: LayeredTarget): void {
    this.job = { probe, job: this.ibl.start(radiance, this.published.get(probe) ?? null) };
  }

  step(): boolean {
    if (!this.job) return true;
    if (!this.ibl.step(this.job.job)) return false;
    const probe = this.job.probe;
    this.published.set(probe, this.job.job.lighting);
    this.job = null;
    this.onPublished?.(probe);
    return true;
  }

  /** A lit probe's specular levels with its compact sources baked in (exports; stalls). */
  readSpecularLevels(probe: number): Array<{ size: number; faces: Float32Array[] }> | null {
    const l = this.published.get(probe);
    return l ? this.ibl.readSpecularLevels(l) : null;
  }

  bytes(probe: number): number {
    return this.published.get(probe)?.bytes ?? 0;
  }

  dropped(probe: number): void {
    const l = this.published.get(probe);
    if (l) this.ibl.release(l);
    this.published.delete(probe);
  }

  /** After a lost context the old lighting died with it: recompute from the restored map. */
  restored(probe: number, radiance: LayeredTarget): void {
    this.published.set(probe, this.ibl.process(radiance, null));
    this.onPublished?.(probe);
  }

  /**
   * After a lost context: the old lighting died with it and the job in flight is
   * dropped; the session then hands back each restored map (restored()).
   */
  restoreGpu(ibl: IblProcessor): void {
    this.ibl = ibl;
    this.job = null;
    this.published.clear();
  }

  dispose(): void {
    const inFlight = this.job?.job.lighting;
    const published = [...this.published.values()];
    for (const l of published) this.ibl.release(l);
    // A first build's job holds lighting not yet published.
    if (inFlight && !published.includes(inFlight)) this.ibl.release(inFlight);
    this.published.clear();
    this.job = null;
  }
}
