// Synthetic frames rendered on the GPU from a real HDR panorama with a simulated
// phone camera, with ground truth: known poses, exposures and the panorama itself.
import type { CalibrationBracket, Frame, SourceCapabilities } from '../frame';
import type { FrameSource } from '../frameSource';
import { decodeWithBrowser, encodeWithBrowser } from '../browserImageCodec';
import { type Panorama, decodeHdr } from '../../common/panorama';
import type { GpuContext } from '../../gpu/gpuContext';
import type { CameraResponse } from '../sessionSchema';
import { SyntheticCameraPass } from './syntheticCamera';
import { type PlannedFrame, type SyntheticConfig, intrinsicsOf, planCalibrationBracket, planSession } from './plan';
import { syntheticCameraResponse, syntheticCapabilities, syntheticFrame } from './syntheticSession';
import type { TrajectoryKind } from './configFromParams';
import { type Trajectory, arUserTrajectory, eurocTrajectory, parseEurocCsv, proceduralTrajectory } from './trajectory';


async function fetchBytes(url: string, what: string): Promise<Uint8Array> {
  let r: Response;
  try {
    r = await fetch(url);
  } catch (e) {
    throw new Error(`could not fetch ${what} ${url}: ${(e as Error).message}`);
  }
  if (!r.ok) throw new Error(`could not fetch ${what} ${url}: HTTP ${r.status} (run npm run setup to fetch the assets)`);
  return new Uint8Array(await r.arrayBuffer());
}

export async function sha256Hex(bytes: Uint8Array): Promise<string> {
  const digest = await crypto.subtle.digest('SHA-256', bytes as BufferSource);
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

export class SyntheticSource implements FrameSource {
  readonly kind = 'synthetic';
  readonly capabilities: SourceCapabilities;
  private pass: SyntheticCameraPass;

  private constructor(
    gpu: GpuContext,
    readonly config: SyntheticConfig,
    readonly panorama: Panorama,
    readonly panoramaSha256: string,
    readonly plan: PlannedFrame[],
  ) {
    this.pass = new SyntheticCameraPass(gpu, panorama, config.width, config.height);
    this.capabilities = syntheticCapabilities(config);
  }

  static async create(gpu: GpuContext, config: SyntheticConfig, trajectory: TrajectoryKind, dataRoot = 'data'): Promise<SyntheticSource> {
    const hdr = await fetchBytes(`${dataRoot}/hdri/${config.panoramaName}`, 'panorama');
    const pano = decodeHdr(hdr);
    let path: Trajectory;
    if (trajectory === 'euroc') {
      const csv = new TextDecoder().decode(await fetchBytes(`${dataRoot}/trajectories/V102_groundtruth.csv`, 'trajectory'));
      path = eurocTrajectory(parseEurocCsv(csv), config.durationSeconds);
    } else if (trajectory === 'ar-user') {
      path = arUserTrajectory(config.seed, config.durationSeconds);
    } else {
      path = proceduralTrajectory(config.seed, config.durationSeconds, { walk: trajectory === 'procedural' });
    }
    return new SyntheticSource(gpu, config, pano, await sha256Hex(hdr), planSession(config, path, pano));
  }

  get label(): string {
    return `synthetic ${this.config.panoramaName} (seed ${this.config.seed}, ${this.config.exposure})`;
  }
  get frameCount(): number {
    return this.plan.length;
  }
  get largestImageSide(): number {
    return Math.max(this.config.width, this.config.height);
  }
  get groundTruthPanorama() {
    return { name: this.config.panoramaName, radianceScale: this.config.radianceScale };
  }
  /** The exact f^-1 tables (metadata camera), or null: the phone-like camera tells nothing. */
  get cameraResponse(): CameraResponse | null {
    return syntheticCameraResponse(this.config);
  }
  timestampOf(index: number): number {
    return this.plan[index]!.timestampSeconds;
  }

  /** The GPU-rendered RGBA8 pixels of frame i (before encoding), for tests and eval. */
  renderPixels(index: number): Uint8Array {
    return this.renderPlanned(this.plan[index]!);
  }

  private renderPlanned(planned: PlannedFrame): Uint8Array {
    const c = this.config;
    return this.pass.render(planned, { intrinsics: intrinsicsOf(c), response: c.response, radianceScale: c.radianceScale, noise: c.noise, seed: c.seed }).slice();
  }

  /** The device's calibration bracket (planCalibrationBracket): RGBA8 images, rows top-down, and their exposure times. */
  renderCalibrationBracket(): CalibrationBracket {
    const bracket = planCalibrationBracket(this.config, this.plan[0]!, this.panorama);
    return { images: bracket.map((p) => this.renderPlanned(p)), seconds: bracket.map((p) => p.exposureSeconds), width: this.config.width, height: this.config.height };
  }

  async calibrationBracket(): Promise<CalibrationBracket | null> {
    return this.renderCalibrationBracket();
  }

  async frame(index: number): Promise<Frame> {
    const c = this.config;
    const mime = c.encoding === 'png' ? 'image/png' : 'image/jpeg';
    const frame = await syntheticFrame(c, this.plan[index]!, () => this.renderPixels(index), async (rgba, w, h) => ({ bytes: await encodeWithBrowser(rgba, w, h, mime, c.jpegQuality), mimeType: mime }));
    if (mime === 'image/jpeg') {
      // JPEG is part of the simulated camera: deliver what a decoder gets back, as a replay would.
      const decoded = await decodeWithBrowser(frame.image.encoded!.bytes, mime);
      frame.image = { ...decoded, encoded: frame.image.encoded! };
    }
    return frame;
  }

  restoreGpu(gpu: GpuContext): void {
    this.pass = new SyntheticCameraPass(gpu, this.panorama, this.config.width, this.config.height);
  }

  dispose(): void {
    this.pass.dispose();
  }
}
