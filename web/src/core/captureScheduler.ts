// Typed per-frame access to the core's capture scheduler. The frame goes into a
// Float64Array shared with wasm memory and the decision comes back in another; the
// field offsets come from the core itself (frameLayout()), so the layout is defined
// once, in the bindings. onFrame() reuses one decision object: no garbage per frame.
import type { CaptureSchedulerHandle, CoreEnums, LumicapCoreModule, PlannedImage, ProbeDistance, ProbeInfo, SchedulerConfig } from './lumicap_core';

export type ExposureSourceName = keyof CoreEnums['ExposureSource'];

/** What the scheduler needs of a frame (see web/src/sources for the full frame model). */
export interface SchedulerFrame {
  timestampSeconds: number;
  imageId: number;
  /** worldFromCamera, metres, WebXR local-floor (Y up, camera looks down -Z). */
  position: readonly [number, number, number];
  /** worldFromCamera unit quaternion x, y, z, w. */
  orientation: readonly [number, number, number, number];
  intrinsics: { fx: number; fy: number; cx: number; cy: number; width: number; height: number };
  exposure: { seconds: number; iso: number; source: ExposureSourceName };
  canSetExposure: boolean;
}

export interface FrameDecision {
  status: number;
  /** Empty when status is 0 (ok). */
  statusText: string;
  probe: number;
  probeCreated: boolean;
  /** Within the capture radius; if not, a far frame (or dropped when farFieldFrames is off). */
  inRadius: boolean;
  /** Horizontal distance to the probe's centre, metres. */
  distanceMetres: number;
  cone: number;
  keep: boolean;
  slot: number;
  replacedImageId: number;
  coneBecameReady: boolean;
  buildNeeded: boolean;
  requestBracket: boolean;
  bracketSeconds: [number, number, number];
}

const INPUT = ['timestampSeconds', 'imageId', 'px', 'py', 'pz', 'qx', 'qy', 'qz', 'qw', 'fx', 'fy', 'cx', 'cy', 'width', 'height', 'exposureSeconds', 'iso', 'exposureSource', 'canSetExposure'] as const;
const OUTPUT = ['status', 'probe', 'probeCreated', 'inRadius', 'distanceMetres', 'cone', 'keep', 'slot', 'replacedImageId', 'coneBecameReady', 'buildNeeded', 'requestBracket', 'bracket0', 'bracket1', 'bracket2'] as const;
type InputName = (typeof INPUT)[number];
type OutputName = (typeof OUTPUT)[number];

function offsets<N extends string>(wanted: readonly N[], actual: string[], which: string): Record<N, number> {
  const out = {} as Record<N, number>;
  for (const name of wanted) {
    const i = actual.indexOf(name);
    if (i < 0) throw new Error(`core frame layout has no ${which} field '${name}': rebuild the wasm core`);
    out[name] = i;
  }
  if (actual.length !== wanted.length) throw new Error(`core frame layout has ${actual.length} ${which} fields, the wrapper knows ${wanted.length}`);
  return out;
}

export class CoreScheduler {
  private readonly handle: CaptureSchedulerHandle;
  private readonly inAt: Record<InputName, number>;
  private readonly outAt: Record<OutputName, number>;
  /** The core's numbering of exposure sources (enumValues): defined once, in the core. */
  private readonly exposureSource: CoreEnums['ExposureSource'];
  private input: Float64Array;
  private output: Float64Array;
  private readonly decision: FrameDecision = {
    status: 0, statusText: '', probe: -1, probeCreated: false, inRadius: false, distanceMetres: 0, cone: -1, keep: false, slot: -1,
    replacedImageId: -1, coneBecameReady: false, buildNeeded: false, requestBracket: false, bracketSeconds: [0, 0, 0],
  };

  /** The configuration in force (defaults filled in). */
  readonly config: SchedulerConfig;
  /** The 54 direction cones' unit directions, 54 x 3 (the core's table). */
  readonly coneDirections: readonly number[];

  constructor(private readonly core: LumicapCoreModule, config: Partial<SchedulerConfig> = {}) {
    const full = { ...core.defaultSchedulerConfig(), ...config };
    this.config = full;
    this.coneDirections = core.coneDirections();
    const problem = core.validateSchedulerConfig(full);
    if (problem) throw new Error(`invalid scheduler configuration: ${problem}`);
    this.exposureSource = core.enumValues().ExposureSource;
    const layout = core.frameLayout();
    this.inAt = offsets(INPUT, layout.input, 'input');
    this.outAt = offsets(OUTPUT, layout.output, 'output');
    this.handle = new core.CaptureScheduler(full);
    this.input = this.handle.inputView();
    this.output = this.handle.outputView();
  }

  /** The decision object is reused by the next call: copy what you keep. */
  onFrame(f: SchedulerFrame): FrameDecision {
    // Views onto wasm memory detach when the memory grows (a new probe can grow it).
    if (this.input.length === 0) this.input = this.handle.inputView();
    const i = this.input;
    const a = this.inAt;
    i[a.timestampSeconds] = f.timestampSeconds;
    i[a.imageId] = f.imageId;
    i[a.px] = f.position[0];
    i[a.py] = f.position[1];
    i[a.pz] = f.position[2];
    i[a.qx] = f.orientation[0];
    i[a.qy] = f.orientation[1];
    i[a.qz] = f.orientation[2];
    i[a.qw] = f.orientation[3];
    i[a.fx] = f.intrinsics.fx;
    i[a.fy] = f.intrinsics.fy;
    i[a.cx] = f.intrinsics.cx;
    i[a.cy] = f.intrinsics.cy;
    i[a.width] = f.intrinsics.width;
    i[a.height] = f.intrinsics.height;
    i[a.exposureSeconds] = f.exposure.seconds;
    i[a.iso] = f.exposure.iso;
    i[a.exposureSource] = this.exposureSource[f.exposure.source];
    i[a.canSetExposure] = f.canSetExposure ? 1 : 0;
    this.handle.onFrame();
    if (this.output.length === 0) this.output = this.handle.outputView();
    const o = this.output;
    const b = this.outAt;
    const d = this.decision;
    d.status = o[b.status]!;
    d.statusText = d.status === 0 ? '' : this.core.frameStatusText(d.status);
    d.probe = o[b.probe]!;
    d.probeCreated = o[b.probeCreated] !== 0;
    d.inRadius = o[b.inRadius] !== 0;
    d.distanceMetres = o[b.distanceMetres]!;
    d.cone = o[b.cone]!;
    d.keep = o[b.keep] !== 0;
    d.slot = o[b.slot]!;
    d.replacedImageId = o[b.replacedImageId]!;
    d.coneBecameReady = o[b.coneBecameReady] !== 0;
    d.buildNeeded = o[b.buildNeeded] !== 0;
    d.requestBracket = o[b.requestBracket] !== 0;
    d.bracketSeconds[0] = o[b.bracket0]!;
    d.bracketSeconds[1] = o[b.bracket1]!;
    d.bracketSeconds[2] = o[b.bracket2]!;
    return d;
  }

  probeCount(): number {
    return this.handle.probeCount();
  }
  probeInfo(probe: number): ProbeInfo | null {
    return this.handle.probeInfo(probe);
  }
  pendingBuilds(): number[] {
    return this.handle.pendingBuilds();
  }
  buildPlan(probe: number): PlannedImage[] {
    return this.handle.buildPlan(probe);
  }
  markBuilt(probe: number): void {
    if (!this.handle.markBuilt(probe)) throw new Error(`no probe ${probe}`);
  }
  /** After a radiometry solve: the kept images' natural-log relative exposures (source estimated). */
  setEstimatedExposures(ids: number[], logExposures: number[]): number {
    return this.handle.setEstimatedExposures(ids, logExposures);
  }
  /** Drops a probe's kept images (their ids returned); the probe keeps its builds and can rebuild from new ones. */
  forgetImages(probe: number): number[] {
    return this.handle.forgetImages(probe);
  }
  nearestProbes(x: number, z: number, k: number): ProbeDistance[] {
    return this.handle.nearestProbes(x, z, k);
  }
  serialize(): Uint8Array {
    return this.handle.serialize();
  }
  /** Throws with the core's reason when the bytes are not a valid state; the state is then unchanged. */
  restore(bytes: Uint8Array): void {
    const problem = this.handle.deserialize(bytes);
    if (problem) throw new Error(`cannot restore capture state: ${problem}`);
  }
  dispose(): void {
    this.handle.delete();
  }
}
