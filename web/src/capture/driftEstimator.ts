// The drift correction's estimate (issue #16), CPU only: the filtered drift and each
// registered image's own offset, from registrations to mosaics (mosaicWeights.ts).
// A registration of image j to a map version aligned it with the build's images k (shares
// w_jk, placed with offsets u_k) and measured its offset z_j; so
//   y_j = z_j - sum_k w_jk u_k = theta_j - sum_k w_jk theta_k + noise
// (theta the true offsets). Its yaw is a measurement of the drift rate over
// span_j = t_j - sum_k w_jk t_k (driftFilter.ts). What is left is the image's own offset
// beyond the drift (its jitter; its pitch and roll) relative to the images it was
// aligned with, whose own offsets are known as far as they were registered themselves:
//   o_j = y_j - rate span_j + sum_k w_jk o_k,
// linear in the rate, so kept as o_j = a_j - rate b_j (a_j = y_j + sum w a_k, b_j = span_j
// + sum w b_k) and following the rate's estimate. An image's orientation is the filtered
// drift at its time plus its own offset (0 until it is registered). That is the
// 'independent' model, the first one, kept to compare: it takes each registration's
// noise as its own, though registrations aligned with the same images share those
// images' jitter (the first maps' images, never registered themselves, bias the rate).
// The 'graph' model (the default, offsetGraph.ts) makes every image's jitter a state instead.
import type { Intrinsics } from '../common/camera';
import { quatConjugate, quatMultiply, quatNormalize } from '../common/quat';
import type { Quat } from '../common/vec';
import { DEFAULT_DRIFT_FILTER, DriftFilter, GRAPH_DRIFT_FILTER, type DriftFilterParameters, quatToRotationVector, rotationVectorToQuat } from './driftFilter';
import { type AlignedTerm, OffsetGraph } from './offsetGraph';
import type { MosaicImage } from './mosaicWeights';

/** Map versions kept for the answers still on their way (each holds its build's image list). */
const MAX_MAP_VERSIONS = 64;
/** Registered images whose own offsets are kept (later registrations build on them), oldest dropped first. */
const MAX_OWN_OFFSETS = 8192;

/** What a new map version needs of each of its build's images. */
export interface BuildImage {
  imageId: number;
  timestampSeconds: number;
  /** The orientation the build accumulated it with (null: its current one). */
  builtOrientation: Quat | null;
  worldFromCamera: { orientation: Quat };
  reportedOrientation: Quat;
  intrinsics: Intrinsics;
  exposureSeconds: number;
  distanceMetres: number;
}

/** One image of a build as the build placed it. */
interface BuiltImage {
  imageId: number;
  timestampSeconds: number;
  /** The offset the build used, used * reported^-1 (rotation vector, radians, world axes). */
  usedOffset: [number, number, number];
  mosaic: MosaicImage;
}

/**
 * An image's own offset beyond the filtered drift: a - rate b about yaw (b: seconds), a
 * about world x and z (radians); `variance` its error's (radians^2, per axis).
 */
interface OwnOffset {
  a: [number, number, number];
  b: number;
  variance: number;
}

/** What an estimate needs of an image. */
export interface EstimatedImage {
  imageId: number;
  timestampSeconds: number;
  reportedOrientation: Quat;
}

export type RegistrationOutcome = 'accepted' | 'implausible' | 'version gone';

/**
 * How registrations are combined: 'graph' (offsetGraph.ts: every image's jitter a state,
 * so registrations aligned with the same images share their error) or 'independent'
 * (each registration's noise taken as its own: a 2-state drift filter and each image's
 * offset fused on its own, above).
 */
export type DriftModel = 'graph' | 'independent';

/** What the capture reads of the drift itself (the frames' correction). */
export interface DriftTrack {
  readonly parameters: DriftFilterParameters;
  readonly rate: number;
  startAt(t: number): void;
  offsetAt(t: number): [number, number, number];
  correctionAt(t: number): Quat;
}

/** The yaw graph's drift part as a DriftTrack. */
class GraphDrift implements DriftTrack {
  constructor(private readonly yaw: OffsetGraph) {}
  get parameters(): DriftFilterParameters {
    return this.yaw.parameters;
  }
  get rate(): number {
    return this.yaw.rate;
  }
  startAt(t: number): void {
    this.yaw.startAt(t);
  }
  offsetAt(t: number): [number, number, number] {
    return [0, this.yaw.driftAt(t), 0];
  }
  correctionAt(t: number): Quat {
    return rotationVectorToQuat(this.offsetAt(t));
  }
}

export class DriftEstimator {
  private readonly independent: DriftFilter;
  /** World x, y (yaw: drifts), z. */
  private readonly graphs: [OffsetGraph, OffsetGraph, OffsetGraph];
  readonly drift: DriftTrack;
  /** Map version -> its build's images as placed (the mosaic a registration to it is aligned with). */
  private readonly versions = new Map<number, BuiltImage[]>();
  private nextVersion = 1;
  /** Registered images' own offsets (by image id; kept after the image is released, later registrations build on them). */
  private readonly ownOffsets = new Map<number, OwnOffset>();

  constructor(
    /** A kept image's far-field weight in the builds, by its distance from the probe's centre (metres; farField.ts). */
    private readonly imageWeight: (distanceMetres: number) => number = () => 1,
    /** CaptureOptions.falloffFraction: the builds' border ramp. */
    private readonly falloffFraction = 0.1,
    readonly model: DriftModel = 'graph',
    parameters: DriftFilterParameters = model === 'graph' ? GRAPH_DRIFT_FILTER : DEFAULT_DRIFT_FILTER,
  ) {
    this.independent = new DriftFilter(parameters);
    this.graphs = [new OffsetGraph(parameters, false), new OffsetGraph(parameters, true), new OffsetGraph(parameters, false)];
    this.drift = model === 'graph' ? new GraphDrift(this.graphs[1]!) : this.independent;
  }

  /**
   * A probe's map was built from `images`: a new map version, whose registrations are
   * aligned with those images as placed. A map without its images (restored from a
   * saved session) has none: no registration against it can be used.
   */
  newMapVersion(images: readonly BuildImage[]): number {
    const version = this.nextVersion++;
    this.versions.set(
      version,
      images.map((img) => {
        const used = img.builtOrientation ?? img.worldFromCamera.orientation;
        return {
          imageId: img.imageId,
          timestampSeconds: img.timestampSeconds,
          usedOffset: quatToRotationVector(quatMultiply(used, quatConjugate(img.reportedOrientation))),
          mosaic: { orientation: [...used], intrinsics: img.intrinsics, exposureSeconds: img.exposureSeconds, falloffFraction: this.falloffFraction, imageWeight: this.imageWeight(img.distanceMetres) },
        };
      }),
    );
    for (const v of this.versions.keys()) {
      if (this.versions.size <= MAX_MAP_VERSIONS) break;
      this.versions.delete(v); // a Map keeps insertion order: the oldest first
    }
    return version;
  }

  /** Images whose yaw jitter is a state of the graph now (tests: bounded). */
  get graphImageStates(): number {
    return this.graphs[1]!.imageStates;
  }

  /** Drift knots that are states of the yaw graph now (tests: bounded). */
  get graphKnotStates(): number {
    return this.graphs[1]!.knotStates;
  }

  /** A version's images as the mosaic weights take them (undefined: pruned or unknown). */
  versionImages(version: number): MosaicImage[] | undefined {
    return this.versions.get(version)?.map((b) => b.mosaic);
  }

  /** A version's image ids, in the order of versionImages. */
  versionImageIds(version: number): number[] {
    return this.versions.get(version)?.map((b) => b.imageId) ?? [];
  }

  /**
   * An accepted registration of `image` to `version`: z its measured offset (rotation
   * vector, radians, world axes: orientation in the map's frame times reported^-1),
   * shares the version's images' shares of the view (mosaicWeights.ts, in version order),
   * variance the registration's own ECC estimate per world axis (rad^2) or null (the
   * graph model weighs by it per eccVarianceGain; the independent model ignores it).
   */
  apply(image: EstimatedImage, version: number, shares: ArrayLike<number>, z: readonly number[], variance: readonly number[] | null = null): RegistrationOutcome {
    const built = this.versions.get(version);
    if (!built || built.length !== shares.length) return 'version gone';
    if (this.model === 'graph') return this.applyToGraphs(image, built, shares, z, variance);
    const { jitterSigma, registrationSigma } = this.independent.parameters;
    const jitter = jitterSigma ** 2;
    const y: [number, number, number] = [z[0]!, z[1]!, z[2]!];
    const a: [number, number, number] = [0, 0, 0];
    let span = image.timestampSeconds;
    let b = 0;
    let sumSquares = 0;
    // The variance of the aligned images' own offsets as estimated (jitter: not registered).
    let alignedVariance = 0;
    for (let k = 0; k < built.length; k++) {
      const w = shares[k]!;
      if (w === 0) continue;
      const placed = built[k]!;
      for (let i = 0; i < 3; i++) y[i]! -= w * placed.usedOffset[i]!;
      span -= w * placed.timestampSeconds;
      sumSquares += w * w;
      const own = this.ownOffsets.get(placed.imageId);
      if (own) {
        for (let i = 0; i < 3; i++) a[i]! += w * own.a[i]!;
        b += w * own.b;
      }
      alignedVariance += w * w * (own?.variance ?? jitter);
    }
    // As a drift measurement the noise is the image's jitter and the registration's error, plus the aligned images' jitter.
    if (!this.independent.update(image.timestampSeconds, y[1], span, registrationSigma ** 2 + jitter * (1 + sumSquares))) return 'implausible';
    // As a measurement of the image's own offset (prior: 0, the jitter's variance) it has
    // the registration's error and the aligned images' estimates' (taken as independent):
    // the two combined by inverse variance, which keeps a chain of registrations from
    // passing the first map's jitter on undamped.
    const measured = registrationSigma ** 2 + alignedVariance;
    const keep = jitter / (jitter + measured);
    this.ownOffsets.set(image.imageId, { a: [keep * (y[0] + a[0]), keep * (y[1] + a[1]), keep * (y[2] + a[2])], b: keep * (span + b), variance: keep * measured });
    for (const id of this.ownOffsets.keys()) {
      if (this.ownOffsets.size <= MAX_OWN_OFFSETS) break;
      this.ownOffsets.delete(id);
    }
    return 'accepted';
  }

  /** The graph model: y = z - sum w u per axis, a measurement of each axis's graph (yaw first: its gate decides). */
  private applyToGraphs(image: EstimatedImage, built: readonly BuiltImage[], shares: ArrayLike<number>, z: readonly number[], variance: readonly number[] | null): RegistrationOutcome {
    const y: [number, number, number] = [z[0]!, z[1]!, z[2]!];
    const aligned: AlignedTerm[] = [];
    for (let k = 0; k < built.length; k++) {
      const w = shares[k]!;
      if (w === 0) continue;
      for (let i = 0; i < 3; i++) y[i]! -= w * built[k]!.usedOffset[i]!;
      aligned.push({ imageId: built[k]!.imageId, timestampSeconds: built[k]!.timestampSeconds, share: w });
    }
    if (!this.graphs[1]!.measure(image.imageId, image.timestampSeconds, y[1], aligned, variance?.[1] ?? null)) return 'implausible';
    this.graphs[0]!.measure(image.imageId, image.timestampSeconds, y[0], aligned, variance?.[0] ?? null);
    this.graphs[2]!.measure(image.imageId, image.timestampSeconds, y[2], aligned, variance?.[2] ?? null);
    return 'accepted';
  }

  /** An image's offset from the latest estimates (rotation vector, radians, world axes): the filtered drift at its time, plus its own once registered. */
  offsetOf(image: EstimatedImage, registered: boolean): [number, number, number] {
    if (this.model === 'graph') {
      const [gx, gy, gz] = this.graphs as [OffsetGraph, OffsetGraph, OffsetGraph];
      return [gx.jitterOf(image.imageId), gy.driftAt(image.timestampSeconds) + gy.jitterOf(image.imageId), gz.jitterOf(image.imageId)];
    }
    const drift = this.independent.offsetAt(image.timestampSeconds);
    const own = registered ? this.ownOffsets.get(image.imageId) : undefined;
    return own ? [own.a[0], drift[1] + own.a[1] - this.independent.rate * own.b, own.a[2]] : drift;
  }

  /** An image's orientation from the latest estimates: offsetOf(image) * reported. */
  orientationOf(image: EstimatedImage, registered: boolean): Quat {
    return quatNormalize(quatMultiply(rotationVectorToQuat(this.offsetOf(image, registered)), image.reportedOrientation));
  }
}
