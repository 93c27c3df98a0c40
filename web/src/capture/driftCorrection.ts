// Pose-drift correction (issue #16; thesis 5.1 and 5.4 name orientation drift the main
// error source and propose image alignment against it). Per kept image (HDR):
//   1. the probe's map is rendered into the image's view with its current orientation
//      (gpu/passes/mapView.ts, 160 x 120 grey, read back asynchronously);
//   2. the build's images under the view are found (mosaicWeights.ts): the map there is
//      their mosaic; the rest of the view (fill from older maps, other probes, the
//      pull-push) is masked out;
//   3. the wasm core in a worker (core/coreWorker.ts) registers the image to it with a
//      rotation-constrained ECC (rotation_registration.h), or refuses a weak result;
//   4. an accepted registration goes to the estimate (driftEstimator.ts): a measurement
//      of the drift rate, and the image's own offset relative to the images it was
//      aligned with.
// Every image takes the filtered drift at its time plus its own offset once registered;
// builds accumulate those; a probe whose images moved by more than REBUILD_AFTER_DEGREES
// since its last build is rebuilt (CaptureSession). Images kept before their probe had a
// map, or refused for lack of map data under their view, are registered to a later
// version they are part of where other images hold most of their view (retry; the graph
// model). The main thread does no registration: it renders, reads
// back, finds the shares and posts.
import type { Intrinsics } from '../common/camera';
import type { CoreWorker } from '../core/coreWorker';
import { quatConjugate, quatMultiply, quatNormalize, quatRotate } from '../common/quat';
import type { Quat } from '../common/vec';
import type { GpuContext } from '../gpu/gpuContext';
import { MapViewPass, type PendingMapView } from '../gpu/passes/mapView';
import type { LayeredTarget } from '../gpu/targets';
import { angleBetweenDegrees, quatToRotationVector } from './driftFilter';
import { type BuildImage, DriftEstimator, type DriftModel, type DriftTrack } from './driftEstimator';
import { MOSAIC_GRID, type MosaicShares, mosaicWeights } from './mosaicWeights';
import type { StoredImage } from './imageStore';

/** The registration image's width (pixels): half the kept image's 320, about 0.4 degrees per pixel at 64 degrees. */
export const REGISTRATION_WIDTH_PX = 160;
/** A probe is rebuilt once its images' corrected orientations moved by more than this since its last build. */
export const REBUILD_AFTER_DEGREES = 0.1;
/** The map must have data of its own images under at least this share of the view to be worth a registration (the core refuses under 0.3: RotationRegistrationOptions.minOverlap). */
const MIN_MAP_COVERAGE = 0.3;
/** A new map version registers at most this many of its images that have no registration of their own (DriftCorrection.retry). */
export const RETRIES_PER_VERSION = 8;
/** An image retried against a version must hold at most this share of its own view there (the rest: other images it is aligned with). */
export const MAX_OWN_SHARE = 0.5;

/** How an image's orientation is corrected: by the filter until its own registration is accepted. */
export type RegistrationState = 'waiting' | 'pending' | 'registered' | 'refused';

export interface DriftStats {
  requested: number;
  /** Of the requests, those made again against a new map version (retry). */
  retried: number;
  registered: number;
  /** Refused by the core (texture, correlation, overlap, size), for lack of the map's own data in view, or by the filter's gate. */
  refused: number;
  /** The last refusal's reason, for the overlay. */
  lastRefusal: string;
  /** Why the worker is gone (capture goes on uncorrected), or null. */
  workerFailure: string | null;
}

/**
 * What the correction did, in order, for the eval's per-frame trace (bounded): each
 * answer applied (the offset measured, the shares of the build's images it was aligned with,
 * accepted or why not, the filter's state after) and each new map version (its images
 * as placed), so the truth of a synthetic session can be joined to it. Angles in
 * radians, times in the frames' seconds.
 */
export type DriftTraceEvent =
  | { kind: 'registration'; imageId: number; version: number; t: number; reported: Quat; measured: [number, number, number] | null; shares: Array<[number, number]>; uncovered: number; accepted: boolean; reason: string; thetaAfter: number; rateAfter: number; variance: [number, number, number] | null }
  | { kind: 'version'; version: number; probe: number; t: number; images: Array<{ imageId: number; reported: Quat; used: Quat }> };

/** The trace's length bound (events): a 60 s eval scene makes a few hundred. */
const MAX_TRACE_EVENTS = 4096;

interface InFlight {
  imageId: number;
  probe: number;
  /** The map version rendered. */
  version: number;
  /** The orientation the map was rendered with (the image's at request time). */
  used: Quat;
  /** The registration image's intrinsics in OpenCV's convention (pixel centres at integers). */
  cv: { fx: number; fy: number; cx: number; cy: number };
  read: PendingMapView | null;
  /** The build's images under the view (null: the version's images are not known). */
  mosaic: MosaicShares | null;
  answer: Promise<void> | null;
}

export class DriftCorrection {
  readonly estimator: DriftEstimator;
  private pass: MapViewPass;
  private readonly inFlight: InFlight[] = [];
  /** Answers as they came back (the worker answers in request order), applied on the next poll, never inside a promise callback mid-frame. */
  private readonly answers: Array<{ flight: InFlight; rotation: Quat | null; covariance: readonly number[] | null; reason: string }> = [];
  private readonly staleProbes = new Set<number>();
  readonly trace: DriftTraceEvent[] = [];
  readonly stats: DriftStats = { requested: 0, retried: 0, registered: 0, refused: 0, lastRefusal: '', workerFailure: null };

  constructor(
    gpu: GpuContext,
    private readonly worker: CoreWorker,
    /** A kept image's far-field weight in the builds, by its distance from the probe's centre (metres; farField.ts). */
    imageWeight: (distanceMetres: number) => number = () => 1,
    /** CaptureOptions.falloffFraction: the builds' border ramp. */
    falloffFraction = 0.1,
    model: DriftModel = 'graph',
  ) {
    this.pass = new MapViewPass(gpu);
    this.estimator = new DriftEstimator(imageWeight, falloffFraction, model);
  }

  /** The drift itself (the frames' correction). */
  get filter(): DriftTrack {
    return this.estimator.drift;
  }

  /** The orientation to use for a frame reported at time t: C(t) * reported. */
  orientationFor(reported: Quat, t: number): Quat {
    return quatNormalize(quatMultiply(this.filter.correctionAt(t), reported));
  }

  /**
   * A probe's map was built from `images` (accumulated with their builtOrientation): a
   * new map version (driftEstimator.ts), traced.
   */
  newMapVersion(probe: number, t: number, images: readonly BuildImage[]): number {
    const version = this.estimator.newMapVersion(images);
    if (this.trace.length < MAX_TRACE_EVENTS) {
      this.trace.push({ kind: 'version', version, probe, t, images: images.map((img) => ({ imageId: img.imageId, reported: [...img.reportedOrientation], used: [...(img.builtOrientation ?? img.worldFromCamera.orientation)] })) });
    }
    return version;
  }

  /** Starts the registration of a kept image to its probe's map (next polls carry it on). */
  request(image: StoredImage, map: LayeredTarget, version: number, inverseResponse: WebGLTexture): void {
    if (this.worker.failure) {
      this.stats.workerFailure = this.worker.failure;
      return;
    }
    const intrinsics = registrationIntrinsics(image.intrinsics);
    // The build's images under the view (null: the version's images are not known here).
    const built = this.estimator.versionImages(version);
    const mosaic = built && built.length > 0 ? mosaicWeights({ orientation: image.worldFromCamera.orientation, intrinsics }, built) : null;
    this.start(image, map, version, inverseResponse, intrinsics, mosaic);
  }

  /**
   * A new map version of a probe: its build's images without a registration of their own
   * (kept before any map, or refused: no map data under their view then) are registered
   * to it, where the version's other images hold most of their view (their own share at
   * most MAX_OWN_SHARE: registered to a map it dominates, an image mostly finds itself).
   * The graph model only: it knows such a registration is aligned partly with the image
   * itself; the independent model's own offsets do not. At most RETRIES_PER_VERSION,
   * oldest first (a session's first images were never registered). Returns the requests.
   */
  retry(images: readonly StoredImage[], map: LayeredTarget, version: number, inverseResponse: WebGLTexture): number {
    if (this.estimator.model !== 'graph' || this.worker.failure) return 0;
    const built = this.estimator.versionImages(version);
    const ids = this.estimator.versionImageIds(version);
    if (!built || built.length === 0) return 0;
    let requested = 0;
    let tried = 0;
    const candidates = images.filter((img) => img.registration === 'waiting' || img.registration === 'refused').sort((a, b) => a.timestampSeconds - b.timestampSeconds);
    for (const image of candidates) {
      if (requested >= RETRIES_PER_VERSION || tried >= 2 * RETRIES_PER_VERSION) break;
      tried++;
      const intrinsics = registrationIntrinsics(image.intrinsics);
      const mosaic = mosaicWeights({ orientation: image.worldFromCamera.orientation, intrinsics }, built);
      const own = ids.indexOf(image.imageId);
      if (own >= 0 && mosaic.shares[own]! > MAX_OWN_SHARE) continue;
      this.start(image, map, version, inverseResponse, intrinsics, mosaic);
      requested++;
    }
    this.stats.retried += requested;
    return requested;
  }

  private start(image: StoredImage, map: LayeredTarget, version: number, inverseResponse: WebGLTexture, intrinsics: Intrinsics, mosaic: MosaicShares | null): void {
    const used: Quat = [...image.worldFromCamera.orientation];
    const read = this.pass.render({ radiance: map.texture, image: image.texture, inverseResponse, worldFromCamera: image.worldFromCamera, intrinsics, exposureSeconds: image.exposureSeconds });
    image.registration = 'pending';
    this.stats.requested++;
    const cv = { fx: intrinsics.fx, fy: intrinsics.fy, cx: intrinsics.cx - 0.5, cy: intrinsics.cy - 0.5 };
    this.inFlight.push({ imageId: image.imageId, probe: image.probe, version, used, cv, read, mosaic, answer: null });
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
    for (const { flight, rotation, covariance, reason } of this.answers.splice(0)) {
      const img = images(flight.imageId);
      if (!img) continue; // released meanwhile
      const refuse = (why: string, measured: [number, number, number] | null) => {
        img.registration = 'refused';
        this.stats.refused++;
        this.stats.lastRefusal = why;
        this.note(img, flight, measured, false, why, null);
      };
      if (!rotation || !flight.mosaic) {
        refuse(reason, null);
        continue;
      }
      // In the map's frame true = used * rotation (camera frame); the offset z = that * reported^-1.
      const measured = quatNormalize(quatMultiply(flight.used, rotation));
      const z = quatToRotationVector(quatMultiply(measured, quatConjugate(img.reportedOrientation)));
      const variance = covariance ? worldAxisVariances(measured, covariance) : null;
      const outcome = this.estimator.apply(img, flight.version, flight.mosaic.shares, z, variance);
      if (outcome !== 'accepted') {
        refuse(outcome === 'implausible' ? `a ${angleBetweenDegrees(measured, flight.used).toFixed(2)} degree answer the drift filter found implausible` : 'its map version is gone', z);
        continue;
      }
      img.registration = 'registered';
      this.stats.registered++;
      this.note(img, flight, z, true, '', variance);
    }
    this.refresh(all());
    this.stats.workerFailure = this.worker.failure;
    return true;
  }

  private note(img: StoredImage, flight: InFlight, measured: [number, number, number] | null, accepted: boolean, reason: string, variance: [number, number, number] | null): void {
    if (this.trace.length >= MAX_TRACE_EVENTS) return;
    const ids = this.estimator.versionImageIds(flight.version);
    const shares: Array<[number, number]> = [];
    flight.mosaic?.shares.forEach((w, k) => w > 0 && ids[k] !== undefined && shares.push([ids[k]!, w]));
    const t = img.timestampSeconds;
    this.trace.push({ kind: 'registration', imageId: img.imageId, version: flight.version, t, reported: [...img.reportedOrientation], measured, shares, uncovered: flight.mosaic?.uncovered ?? 1, accepted, reason, thetaAfter: this.filter.offsetAt(t)[1], rateAfter: this.filter.rate, variance });
  }

  /** The filter's correction at time t, degrees about world y (yaw), x, z. */
  offsetDegreesAt(t: number): [number, number, number] {
    const c = this.filter.offsetAt(t);
    return [(c[1] * 180) / Math.PI, (c[0] * 180) / Math.PI, (c[2] * 180) / Math.PI];
  }

  /** Every image's orientation from the latest estimates. */
  refresh(images: readonly StoredImage[]): void {
    for (const img of images) img.worldFromCamera.orientation = this.estimatedOrientation(img);
  }

  /** An image's orientation from the latest estimates: the filtered drift at its time, plus its own offset once registered. */
  estimatedOrientation(img: StoredImage): Quat {
    return this.estimator.orientationOf(img, img.registration === 'registered');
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

  /** Reads a finished view back, masks it to where the map holds its own images' data, and posts it to the worker. */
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
    const [cols, rows] = MOSAIC_GRID;
    let covered = 0;
    for (let i = 0; i < n; i++) {
      camera[i] = pixels[4 * i]!;
      map[i] = pixels[4 * i + 1]!;
      const x = i % width;
      const row = (i - x) / width;
      const own = f.mosaic ? f.mosaic.covered[Math.min(rows - 1, Math.floor((row * rows) / height)) * cols + Math.min(cols - 1, Math.floor((x * cols) / width))]! : 0;
      mask[i] = own && pixels[4 * i + 2]! >= 0.5 ? 1 : 0;
      covered += mask[i]!;
    }
    const done = (rotation: Quat | null, reason: string, covariance: readonly number[] | null = null) => {
      this.answers.push({ flight: f, rotation, covariance, reason });
      this.inFlight.splice(this.inFlight.indexOf(f), 1);
    };
    if (covered / n < MIN_MAP_COVERAGE) {
      const why = f.mosaic ? `the map has data of its own images under only ${Math.round((100 * covered) / n)}% of the view` : 'the map version is not known here (restored from a saved session, or pruned)';
      f.answer = Promise.resolve().then(() => done(null, why));
      return;
    }
    f.answer = this.worker
      .requestRegistration({ camera, map, mask, width, height, ...f.cv })
      .then(
        (r) => done(r.ok ? glCameraRotation(r.rotation) : null, r.error, r.ok && r.covariance?.length === 9 && r.covariance.every(Number.isFinite) ? r.covariance : null),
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

/** A kept image's intrinsics scaled to the registration image (REGISTRATION_WIDTH_PX wide). */
function registrationIntrinsics(k: Intrinsics): Intrinsics {
  const s = REGISTRATION_WIDTH_PX / k.width;
  const height = Math.round(k.height * s);
  return { fx: k.fx * s, fy: (k.fy * height) / k.height, cx: k.cx * s, cy: (k.cy * height) / k.height, width: REGISTRATION_WIDTH_PX, height };
}

/**
 * A registration's error covariance (rad^2; the camera-frame rotation vector in OpenCV
 * axes, row-major: rotation_registration.h) as the variances of the offset z's world
 * axes x, y (yaw), z. The correction composes on the right, measured = used R exp(d_gl),
 * d_gl = F d_cv with F = diag(1, -1, -1) (OpenCV to GL axes), and measured exp(d) =
 * exp(M d) measured with M the rotation of `measured`: so Sigma_world = (M F) Sigma (M F)^T.
 */
export function worldAxisVariances(measured: Quat, covariance: readonly number[]): [number, number, number] {
  // Columns of M F: M's columns (the camera's axes in the world), y and z negated.
  const columns = [quatRotate(measured, [1, 0, 0]), quatRotate(measured, [0, -1, 0]), quatRotate(measured, [0, 0, -1])];
  const out: [number, number, number] = [0, 0, 0];
  for (let r = 0; r < 3; r++) {
    let v = 0;
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) v += columns[i]![r]! * covariance[i * 3 + j]! * columns[j]![r]!;
    out[r] = v;
  }
  return out;
}

/**
 * An OpenCV-axes camera rotation (x right, y down, z forward) as the GL-axes one the
 * capture uses (x right, y up, z back): conjugation by diag(1, -1, -1), a half-turn
 * about x, which negates the quaternion's y and z.
 */
export function glCameraRotation(q: readonly number[]): Quat {
  return [q[0]!, -q[1]!, -q[2]!, q[3]!];
}
