// Pose-drift correction (issue #16; thesis 5.1 and 5.4 name orientation drift the main
// error source and propose image alignment against it). Per kept image (HDR):
//   1. the probe's map is rendered into the image's view with its current orientation
//      (gpu/passes/mapView.ts, 160 x 120 grey, read back asynchronously);
//   2. the wasm core in a worker (core/coreWorker.ts) registers the image to it with a
//      rotation-constrained ECC (rotation_registration.h), or refuses a weak result;
//   3. an accepted registration is a measurement of the drift filter (driftFilter.ts):
//      the image's offset in the map's frame, theta(t) - b_v for the map's version v.
//      A registered image takes that offset plus the map's estimated bias; every other
//      image and every new frame takes the filtered drift theta(t). Builds accumulate
//      the corrected orientations; a probe whose images moved by more than
//      REBUILD_AFTER_DEGREES since its last build is rebuilt (CaptureSession).
// Images kept before their probe had a map keep the filter's correction: registered to
// the map they make up, they mostly found themselves (in the eval their yaw stayed 0.25-0.3
// degrees off, and every later image registered to that map inherited it). The main
// thread does no registration: it renders, reads back and posts.
import type { CoreWorker } from '../core/coreWorker';
import { quatConjugate, quatMultiply, quatNormalize } from '../common/quat';
import type { Quat } from '../common/vec';
import type { GpuContext } from '../gpu/gpuContext';
import { MapViewPass, type PendingMapView } from '../gpu/passes/mapView';
import type { LayeredTarget } from '../gpu/targets';
import { DriftFilter, angleBetweenDegrees, quatToRotationVector, rotationVectorToQuat } from './driftFilter';
import type { StoredImage } from './imageStore';

/** The registration image's width (pixels): half the kept image's 320, about 0.4 degrees per pixel at 64 degrees. */
export const REGISTRATION_WIDTH_PX = 160;
/** A probe is rebuilt once its images' corrected orientations moved by more than this since its last build. */
export const REBUILD_AFTER_DEGREES = 0.1;
/** The map must have data under at least this share of the view to be worth a registration (the core refuses under 0.3: RotationRegistrationOptions.minOverlap). */
const MIN_MAP_COVERAGE = 0.3;

/** How an image's orientation is corrected: by the filter until its own registration is accepted. */
export type RegistrationState = 'waiting' | 'pending' | 'registered' | 'refused';

export interface DriftStats {
  requested: number;
  registered: number;
  /** Refused by the core (texture, correlation, overlap, size) or by the filter's gate. */
  refused: number;
  /** The last refusal's reason, for the overlay. */
  lastRefusal: string;
  /** Why the worker is gone (capture goes on uncorrected), or null. */
  workerFailure: string | null;
}

interface InFlight {
  imageId: number;
  probe: number;
  /** The map version rendered (its bias is the filter's). */
  version: number;
  /** The orientation the map was rendered with (the image's at request time). */
  used: Quat;
  /** The registration image's intrinsics in OpenCV's convention (pixel centres at integers). */
  cv: { fx: number; fy: number; cx: number; cy: number };
  read: PendingMapView | null;
  answer: Promise<void> | null;
}

export class DriftCorrection {
  readonly filter = new DriftFilter();
  private pass: MapViewPass;
  private readonly inFlight: InFlight[] = [];
  /** Answers as they came back (the worker answers in request order), applied on the next poll, never inside a promise callback mid-frame. */
  private readonly answers: Array<{ flight: InFlight; rotation: Quat | null; reason: string }> = [];
  private readonly staleProbes = new Set<number>();
  readonly stats: DriftStats = { requested: 0, registered: 0, refused: 0, lastRefusal: '', workerFailure: null };

  constructor(
    gpu: GpuContext,
    private readonly worker: CoreWorker,
  ) {
    this.pass = new MapViewPass(gpu);
  }

  /** The orientation to use for a frame reported at time t: C(t) * reported. */
  orientationFor(reported: Quat, t: number): Quat {
    return quatNormalize(quatMultiply(this.filter.correctionAt(t), reported));
  }

  /** Starts the registration of a kept image to its probe's map (next polls carry it on). */
  request(image: StoredImage, map: LayeredTarget, version: number, inverseResponse: WebGLTexture): void {
    if (this.worker.failure) {
      this.stats.workerFailure = this.worker.failure;
      return;
    }
    const k = image.intrinsics;
    const s = REGISTRATION_WIDTH_PX / k.width;
    const width = REGISTRATION_WIDTH_PX;
    const height = Math.round(k.height * s);
    const used: Quat = [...image.worldFromCamera.orientation];
    const intrinsics = { fx: k.fx * s, fy: (k.fy * height) / k.height, cx: k.cx * s, cy: (k.cy * height) / k.height, width, height };
    const read = this.pass.render({ radiance: map.texture, image: image.texture, inverseResponse, worldFromCamera: image.worldFromCamera, intrinsics, exposureSeconds: image.exposureSeconds });
    image.registration = 'pending';
    this.stats.requested++;
    const cv = { fx: intrinsics.fx, fy: intrinsics.fy, cx: intrinsics.cx - 0.5, cy: intrinsics.cy - 0.5 };
    this.inFlight.push({ imageId: image.imageId, probe: image.probe, version, used, cv, read, answer: null });
  }

  /**
   * One frame's share: finished read-backs go to the worker; answers that came back are
   * applied (in request order) to `images`, and every image's orientation follows the
   * filter's new estimate. Returns true when answers were applied.
   */
  poll(images: (id: number) => StoredImage | undefined, all: () => readonly StoredImage[], wait = false): boolean {
    for (const f of this.inFlight) if (f.read && !f.answer) this.post(f, wait);
    if (this.answers.length === 0) {
      this.stats.workerFailure = this.worker.failure;
      return false;
    }
    for (const { flight, rotation, reason } of this.answers.splice(0)) {
      const img = images(flight.imageId);
      if (!img) continue; // released meanwhile
      if (!rotation) {
        img.registration = 'refused';
        this.stats.refused++;
        this.stats.lastRefusal = reason;
        continue;
      }
      // In the map's frame true = used * rotation (camera frame); the offset z = that * reported^-1.
      const measured = quatNormalize(quatMultiply(flight.used, rotation));
      const z = quatToRotationVector(quatMultiply(measured, quatConjugate(img.reportedOrientation)));
      if (!this.filter.update(img.timestampSeconds, z, flight.version)) {
        img.registration = 'refused';
        this.stats.refused++;
        this.stats.lastRefusal = `a ${angleBetweenDegrees(measured, flight.used).toFixed(2)} degree answer the drift filter found implausible`;
        continue;
      }
      img.registration = 'registered';
      img.registeredOffset = z;
      img.registeredVersion = flight.version;
      this.stats.registered++;
    }
    this.refresh(all());
    this.stats.workerFailure = this.worker.failure;
    return true;
  }

  /** The filter's correction at time t, degrees about world y (yaw), x, z. */
  offsetDegreesAt(t: number): [number, number, number] {
    const c = this.filter.offsetAt(t);
    return [(c[1] * 180) / Math.PI, (c[0] * 180) / Math.PI, (c[2] * 180) / Math.PI];
  }

  /**
   * Every image's orientation from the latest estimates: a registered one its offset in
   * its map's frame plus that map's bias, the others the filtered drift at their time.
   */
  refresh(images: readonly StoredImage[]): void {
    for (const img of images) {
      if (img.registration === 'registered' && img.registeredOffset) {
        const b = this.filter.biasOf(img.registeredVersion);
        const offset = img.registeredOffset.map((v, i) => v + b[i]!);
        img.worldFromCamera.orientation = quatNormalize(quatMultiply(rotationVectorToQuat(offset), img.reportedOrientation));
      } else {
        img.worldFromCamera.orientation = this.orientationFor(img.reportedOrientation, img.timestampSeconds);
      }
    }
  }

  /** Marks a probe for a rebuild: its images moved since it was built. */
  markStale(probe: number): void {
    this.staleProbes.add(probe);
  }

  /** Probes due a rebuild for moved images (the caller clears one when it builds it). */
  get stale(): ReadonlySet<number> {
    return this.staleProbes;
  }

  built(probe: number): void {
    this.staleProbes.delete(probe);
  }

  /** Registrations not yet applied. */
  get pendingCount(): number {
    return this.inFlight.length + this.answers.length;
  }

  /** Waits for every registration in flight and applies them (tests, the eval: deterministic). Returns true when any was applied. */
  async settle(images: (id: number) => StoredImage | undefined, all: () => readonly StoredImage[]): Promise<boolean> {
    let applied = false;
    for (let guard = 0; guard < 1000 && this.inFlight.length > 0; guard++) {
      for (const f of this.inFlight) if (f.read && !f.answer) this.post(f, true);
      await Promise.all(this.inFlight.map((f) => f.answer));
      applied = this.poll(images, all) || applied;
    }
    return this.poll(images, all) || applied;
  }

  /** Reads a finished view back and posts it to the worker. */
  private post(f: InFlight, wait: boolean): void {
    const pixels = this.pass.collect(f.read!, wait);
    if (!pixels) return;
    f.read = null;
    const n = pixels.length / 4;
    const width = REGISTRATION_WIDTH_PX;
    const height = n / width;
    const camera = new Float32Array(n);
    const map = new Float32Array(n);
    const mask = new Uint8Array(n);
    let covered = 0;
    for (let i = 0; i < n; i++) {
      camera[i] = pixels[4 * i]!;
      map[i] = pixels[4 * i + 1]!;
      mask[i] = pixels[4 * i + 2]! >= 0.5 ? 1 : 0;
      covered += mask[i]!;
    }
    const done = (rotation: Quat | null, reason: string) => {
      this.answers.push({ flight: f, rotation, reason });
      this.inFlight.splice(this.inFlight.indexOf(f), 1);
    };
    if (covered / n < MIN_MAP_COVERAGE) {
      f.answer = Promise.resolve().then(() => done(null, `the map has data under only ${Math.round((100 * covered) / n)}% of the view`));
      return;
    }
    f.answer = this.worker
      .requestRegistration({ camera, map, mask, width, height, ...f.cv })
      .then(
        (r) => done(r.ok ? glCameraRotation(r.rotation) : null, r.error),
        (e: Error) => done(null, e.message),
      );
  }

  /**
   * After a lost context: the pass made again; reads in flight are gone with the old
   * context (their images too), registrations already posted still come back. The
   * filter (CPU state) carries on.
   */
  restoreGpu(gpu: GpuContext): void {
    for (let i = this.inFlight.length - 1; i >= 0; i--) if (this.inFlight[i]!.read) this.inFlight.splice(i, 1);
    this.pass = new MapViewPass(gpu);
  }

  dispose(): void {
    for (const f of this.inFlight) if (f.read) this.pass.release(f.read);
    this.inFlight.length = 0;
    this.pass.dispose();
  }
}

/**
 * An OpenCV-axes camera rotation (x right, y down, z forward) as the GL-axes one the
 * capture uses (x right, y up, z back): conjugation by diag(1, -1, -1), a half-turn
 * about x, which negates the quaternion's y and z.
 */
export function glCameraRotation(q: readonly number[]): Quat {
  return [q[0]!, -q[1]!, -q[2]!, q[3]!];
}
