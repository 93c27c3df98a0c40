// One scene of `npm run eval`, in the page: a synthetic session (known ground truth)
// through the real capture pipeline, then every method's radiance map against the
// truth. Three capture engines take the same frames (the session is planned up front,
// so their core decisions are identical): lumicap's HDR, the thesis's HDR as written
// (THESIS_HDR) and the thesis's SDR baseline. The metrics are defined in
// tools/eval/report.mjs (the report states them next to the tables).
import { THESIS_HDR, THESIS_SDR } from '../capture/captureOptions';
import type { ClippedSourcesOfBuild } from '../capture/clippedSources';
import { EVAL_EXTRACTION_READ_FRAMES } from '../capture/extractionReadback';
import { createForwardResponseTexture } from '../capture/inverseResponseTexture';
import type { LumicapCoreModule } from '../core/lumicap_core';
import type { GpuContext } from '../gpu/gpuContext';
import { EquirectToCubePass } from '../gpu/passes/equirectToCube';
import { sampleSpecularGrid } from './gridSample';
import { type LayeredTarget, createCubeTarget, disposeTarget, readFaces, uploadCubeFaces } from '../gpu/targets';
import { directionToTexel, faceSolidAngles, texelDirection } from '../common/cubeMath';
import type { Pose } from '../common/camera';
import { type CompactSourceMode, IblProcessor, type ProbeLighting } from '../ibl/iblProcessor';
import { ProbePipeline } from '../ibl/probePipeline';
import { sh9Irradiance } from '../ibl/sh9';
import { type Mat4, clipFromCamera, cameraFromWorld, multiply } from '../render/cameraMatrices';
import { loadGltfAsset } from '../render/gltfAsset';
import { ObjectRenderer } from '../render/objectRenderer';
import { floorAhead, standingTransform } from '../render/placement';
import { neutralPanorama } from '../render/sceneLighting';
import { sphereScene } from '../render/sphereScene';
import { type Frame, type SourceCapabilities, releaseFrame } from '../sources/frame';
import type { TrajectoryKind } from '../sources/synthetic/configFromParams';
import { type ResponseName, inverseResponseTables, srgbEncode } from '../common/cameraResponse';
import { angleBetweenDegrees, quatToRotationVector } from '../capture/driftFilter';
import type { DriftModel } from '../capture/driftEstimator';
import { quatConjugate, quatMultiply } from '../common/quat';
import { DEFAULT_SYNTHETIC, REALISTIC_POSES, type SyntheticConfig, intrinsicsOf } from '../sources/synthetic/plan';
import { SyntheticSource } from '../sources/synthetic/syntheticSource';
import { calibrateBracketCurve } from '../app/calibration';
import { type CapturedMethod, FILL_ROWS, FILL_ROW_ENGINES, METHODS, type MethodName, PHONE_METHODS } from './evalMethods';
import { type CubeFaces, compareCubes } from './cubeMetrics';
import { toBase64 } from '../common/base64';
import { cubeToEquirect } from '../export/equirect';
import { probeFiles } from '../export/probeExport';
import { snapshotProbe } from '../export/probeSnapshot';
import { encodeRadianceHdr } from '../export/radianceHdr';
import { objectRmsDb } from './imageMetrics';
import { viewCeiling } from './viewCeiling';

export interface EvalSceneSpec {
  id: string;
  panorama: string;
  kind: 'indoor' | 'outdoor';
  trajectory: TrajectoryKind;
  /** Auto-exposure scenes also run the phone engines (the same frames without exposure times or response). */
  exposure: 'bracketed' | 'auto';
  /** The synthetic camera's response curve (common/cameraResponse.ts). */
  response: ResponseName;
  seed: number;
  /** The tracker's yaw drift (degrees per minute; REALISTIC_POSES' 3 when absent): a stress scene has 10. */
  driftDegreesPerMinute?: number;
}

export interface EvalSettings {
  durationSeconds: number;
  fps: number;
  width: number;
  height: number;
  faceSize: number;
  /** Side of one rendered object image (the sphere row is 4 of them wide). */
  renderSize: number;
  thumbnails: boolean;
  /** Also return the evaluated probe of lumicap's engines as export files, and the truth as .hdr (npm run eval -- --export). */
  exportProbes?: boolean;
  /** The IBL of every engine and of the truth: compact sources as lights (default) or all prefiltered (npm run eval -- --compact-sources off). */
  compactSources?: CompactSourceMode;
  /** Where every engine's radiometry solves run: the core's worker (default) or the main thread (npm run eval -- --solves main: the first version). */
  radiometryThread?: 'worker' | 'main';
  /** How every drift-corrected engine combines its registrations: 'graph' (default) or 'independent' (npm run eval -- --drift-model independent: the first model). */
  driftModel?: DriftModel;
}

/** What the phone engines recovered against the truth (their last radiometry solve). */
export interface RadiometryAccuracy {
  /** Images in the solve. */
  images: number;
  /** |estimated / true - 1| of each image's exposure relative to the first image of the solve: median, 90th percentile. */
  exposureErrorMedian: number;
  exposureErrorP90: number;
  /** RMSE of log f^-1 over codes 16..240 against the true curve, per channel. */
  responseLogRmse: [number, number, number];
  responseSolved: boolean;
  message: string;
}

export interface MethodResult {
  method: MethodName;
  /** Solid-angle fraction of texels whose value comes mostly from data (alpha >= 0.5). */
  coverage: number;
  /** Log-radiance RMSE over covered texels (null: the method has none), after `scale`. */
  radianceLogRmse: number | null;
  /** The same over the whole sphere (ambient fill counted), same scale. */
  radianceLogRmseSphere: number;
  scale: number;
  irradianceRelRmse: number;
  specularRelRmse: { r025: number; r050: number };
  renderDb: { spheres: number; lantern: number };
  peakRatio: number;
  /** The probe scored (the engine's built probe nearest the object: the one that would light it); -1 for fixed maps. */
  probe: number;
  /** Phone engines with exposures from the pixels: what they recovered. */
  radiometry?: RadiometryAccuracy;
  /** Captured HDR methods: the true orientation error of the kept images (degrees). */
  orientation?: OrientationAccuracy;
  /** Captured methods: the sphere's share inside any image the engine holds at the end, at its true orientation (images evicted earlier not counted). */
  keptViewCoverage?: number;
}

/**
 * The kept images' true orientation error (degrees, the angle between the orientation
 * and the synthetic camera's truth) as the tracker reported it and as the builds use it
 * (after the drift correction), over every image the engine holds at the end.
 */
export interface OrientationAccuracy {
  images: number;
  reportedMedian: number;
  reportedP90: number;
  usedMedian: number;
  usedP90: number;
  /** Registrations accepted and refused (drift correction on), else 0. */
  registered: number;
  refused: number;
  lastRefusal: string;
  /** The correction's trace joined to the truth (drift correction on), degrees: where the error comes from. */
  trace?: DriftTraceTruth;
  /**
   * Per kept image at the end (drift correction on): [image time s, registered 1/0, the
   * error as used about world y (yaw), x, z (degrees: the rotation vector of used *
   * true^-1)]; which part of usedMedian is the drift, which the images' own offsets.
   */
  byImage?: Array<[number, number, number, number, number]>;
}

/**
 * Per registration applied, in order: [image time s, map version, measured yaw offset
 * (null: refused before a measurement), accepted 1/0, the image's true yaw offset, the
 * registration's own error under the mosaic model (measured - (true offset + sum_k w_k
 * (u_k - theta_k)), capture/mosaicWeights.ts), the view's share outside the build's
 * images, the filter's yaw error at the image's time after it, the registration's own
 * ECC standard deviation about world yaw (null: refused or none)]. Per map version:
 * [version, probe, time s, images, their mean yaw error as placed]. Degrees.
 */
export interface DriftTraceTruth {
  registrations: Array<[number, number, number | null, number, number, number | null, number, number, number | null]>;
  versions: Array<[number, number, number, number, number]>;
}

export interface SceneResult {
  spec: EvalSceneSpec;
  settings: EvalSettings;
  frames: number;
  keptImages: number;
  probesCreated: number;
  probesBuilt: number;
  evaluatedProbe: number;
  builds: number;
  firstBuildSeconds: number | null;
  coverage80Seconds: number | null;
  /** Solid-angle fraction of the sphere inside any frame's image at its true orientation (lab/viewCeiling.ts): what the trajectory saw, effective coverage's ceiling. */
  viewCeiling: number;
  /** [session seconds, core coverage estimate of the probe nearest the object]. */
  timeline: Array<[number, number]>;
  /** The device calibration the phone engine got (a bracket of a still view through Debevec and Malik): its f^-1 against the truth. */
  calibration: { ok: boolean; message: string; responseLogRmse: [number, number, number] } | null;
  methods: MethodResult[];
  /**
   * lumicap's clipped sources on the evaluated probe's last build (capture/clippedSources.ts):
   * texels clipped, regions, the most energetic modelled one's direction against the
   * truth's brightest texel (degrees), null without a build.
   */
  clippedSources: { clippedTexels: number; regions: number; modelled: number; mainDirectionErrorDegrees: number | null; notes: string[] } | null;
  /** PNG data URLs: map thumbnails and renders, by name. */
  images: Record<string, string>;
  /** With settings.exportProbes: per method (and 'truth'), its files (export/probeExport.ts), base64. */
  exports?: Record<string, Array<{ name: string; base64: string }>>;
  wallSeconds: number;
}

const SPHERES = [
  { label: 'smooth metal', metallic: 1, roughness: 0.2, baseColor: [0.95, 0.93, 0.88] as const },
  { label: 'rough metal', metallic: 1, roughness: 0.6, baseColor: [0.95, 0.93, 0.88] as const },
  { label: 'smooth dielectric', metallic: 0, roughness: 0.2, baseColor: [0.8, 0.8, 0.8] as const },
  { label: 'rough dielectric', metallic: 0, roughness: 0.6, baseColor: [0.8, 0.8, 0.8] as const },
];

const luminance = (r: number, g: number, b: number) => 0.2126 * r + 0.7152 * g + 0.0722 * b;

function solidAngleMean(faces: CubeFaces, n: number): [number, number, number] {
  const omega = faceSolidAngles(n);
  const s = [0, 0, 0];
  let w = 0;
  for (const f of faces) for (let t = 0; t < n * n; t++) {
    for (let c = 0; c < 3; c++) s[c] = s[c]! + f[t * 4 + c]! * omega[t]!;
    w += omega[t]!;
  }
  return [s[0]! / w, s[1]! / w, s[2]! / w];
}

function constantFaces(n: number, v: readonly number[], alpha: number): CubeFaces {
  return Array.from({ length: 6 }, () => {
    const f = new Float32Array(n * n * 4);
    for (let t = 0; t < n * n; t++) f.set([v[0]!, v[1]!, v[2]!, alpha], t * 4);
    return f;
  });
}

/**
 * The best map in WebXR's default reflection format: the truth box-filtered (solid-angle
 * weighted) to 16 texels per face, exposed like the camera (x the session's median
 * metered exposure), clipped to [0, 1], quantised to sRGB8, back to radiance units, and
 * nearest-upsampled to the evaluation's face size.
 */
function oracleFaces(truth: CubeFaces, n: number, exposureSeconds: number): CubeFaces {
  const m = 16;
  const k = n / m;
  const omega = faceSolidAngles(n);
  return truth.map((f) => {
    const out = new Float32Array(n * n * 4);
    for (let bj = 0; bj < m; bj++) for (let bi = 0; bi < m; bi++) {
      const s = [0, 0, 0];
      let w = 0;
      for (let j = bj * k; j < (bj + 1) * k; j++) for (let i = bi * k; i < (bi + 1) * k; i++) {
        const t = j * n + i;
        for (let c = 0; c < 3; c++) s[c] = s[c]! + f[t * 4 + c]! * omega[t]!;
        w += omega[t]!;
      }
      const v = s.map((x) => {
        const code = Math.round(255 * srgbEncode(Math.min(1, Math.max(0, (x / w) * exposureSeconds))));
        const y = code / 255;
        return (y <= 0.04045 ? y / 12.92 : ((y + 0.055) / 1.055) ** 2.4) / exposureSeconds;
      });
      for (let j = bj * k; j < (bj + 1) * k; j++) for (let i = bi * k; i < (bi + 1) * k; i++) out.set([v[0]!, v[1]!, v[2]!, 1], (j * n + i) * 4);
    }
    return out;
  });
}

/** A float32 cube of the faces' radiance x scale (alpha 1), with room for its mip chain. */
function uploadCube(gl: WebGL2RenderingContext, faces: CubeFaces, n: number, scale: number): LayeredTarget {
  const cube = createCubeTarget(gl, n, gl.RGBA32F, 'eval map', Math.log2(n) + 1);
  uploadCubeFaces(gl, cube, faces.map((face) => {
    const data = new Float32Array(face.length);
    for (let t = 0; t < data.length; t += 4) {
      for (let c = 0; c < 3; c++) data[t + c] = face[t + c]! * scale;
      data[t + 3] = 1;
    }
    return data;
  }));
  return cube;
}

/** Solid-angle-weighted relative RMSE of two cube levels (RGB). */
function relativeRmse(a: CubeFaces, b: CubeFaces, n: number): number {
  const omega = faceSolidAngles(n);
  let sq = 0;
  let ref = 0;
  for (let f = 0; f < 6; f++) for (let t = 0; t < n * n; t++) for (let c = 0; c < 3; c++) {
    sq += omega[t]! * (a[f]![t * 4 + c]! - b[f]![t * 4 + c]!) ** 2;
    ref += omega[t]! * b[f]![t * 4 + c]! ** 2;
  }
  return Math.sqrt(sq / ref);
}

/** 1000 normals on a Fibonacci sphere. */
const NORMALS = Array.from({ length: 1000 }, (_, k) => {
  const z = 1 - (2 * (k + 0.5)) / 1000;
  const r = Math.sqrt(1 - z * z);
  return [r * Math.cos(k * 2.399963229728653), z, r * Math.sin(k * 2.399963229728653)];
});

interface Rendered {
  spheres: Uint8Array;
  lantern: Uint8Array;
}

/** Renders the sphere row and the Lantern under one lighting into an offscreen RGBA8 target. */
class ObjectBench {
  private readonly spheres: ObjectRenderer;
  private readonly lantern: ObjectRenderer;
  private readonly forward: WebGLTexture;
  private readonly fb: WebGLFramebuffer;
  private readonly colour: WebGLRenderbuffer;
  private readonly depth: WebGLRenderbuffer;

  private readonly gl: WebGL2RenderingContext;

  private constructor(gpu: GpuContext, private readonly size: number, spheres: ObjectRenderer, lantern: ObjectRenderer) {
    const gl = gpu.gl;
    this.gl = gl;
    this.spheres = spheres;
    this.lantern = lantern;
    this.forward = createForwardResponseTexture(gl, { kind: 'named', name: 'srgb' });
    this.fb = gl.createFramebuffer()!;
    this.colour = gl.createRenderbuffer()!;
    this.depth = gl.createRenderbuffer()!;
    gl.bindRenderbuffer(gl.RENDERBUFFER, this.colour);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGBA8, 4 * size, size);
    gl.bindRenderbuffer(gl.RENDERBUFFER, this.depth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, 4 * size, size);
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fb);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, this.colour);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, this.depth);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  static async create(gpu: GpuContext, core: LumicapCoreModule, size: number): Promise<ObjectBench> {
    const spheres = new ObjectRenderer(gpu);
    // A row of four spheres 1.25 m apart, seen from 4 m: one `size` square each.
    await spheres.setModel(sphereScene(SPHERES.map((s, i) => ({ center: [(i - 1.5) * 1.25, 0, 0], radius: 0.5, baseColor: s.baseColor, metallic: s.metallic, roughness: s.roughness }))));
    const lantern = new ObjectRenderer(gpu);
    await lantern.setModel(await loadGltfAsset(core, 'data/models/Lantern/glTF/Lantern.gltf'));
    return new ObjectBench(gpu, size, spheres, lantern);
  }

  render(lighting: ProbeLighting, brdfLut: WebGLTexture, exposureSeconds: number): Rendered {
    const gl = this.gl;
    const n = this.size;
    const draw = (renderer: ObjectRenderer, w: number, pose: Pose, fx: number, worldFromObject: Mat4) => {
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.fb);
      gl.viewport(0, 0, w, n);
      gl.clearColor(0, 0, 0, 0);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      const k = { fx, fy: fx, cx: w / 2, cy: n / 2, width: w, height: n };
      renderer.draw({
        clipFromWorld: multiply(clipFromCamera(k), cameraFromWorld(pose)), cameraPosition: pose.position, worldFromObject,
        a: { lighting, scale: 1 }, b: { lighting, scale: 1 }, mixB: 0, brdfLut, forwardResponse: this.forward, exposureSeconds, keepDepth: true,
      });
      const px = new Uint8Array(w * n * 4);
      gl.readPixels(0, 0, w, n, gl.RGBA, gl.UNSIGNED_BYTE, px);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      return px;
    };
    const identity = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
    const spheres = draw(this.spheres, 4 * n, { position: [0, 0, 4], orientation: [0, 0, 0, 1] }, 3.2 * n, identity);
    // The Lantern standing at the origin, as the app places it (0.35 m tall), seen from 1 m.
    const lantern = draw(this.lantern, n, { position: [0, 0.175, 1], orientation: [0, 0, 0, 1] }, 1.95 * n, standingTransform({ min: this.lantern.boundsMin, max: this.lantern.boundsMax }, [0, 0, 0]));
    return { spheres, lantern };
  }

  dispose(): void {
    this.spheres.dispose();
    this.lantern.dispose();
    this.gl.deleteTexture(this.forward);
    this.gl.deleteFramebuffer(this.fb);
    this.gl.deleteRenderbuffer(this.colour);
    this.gl.deleteRenderbuffer(this.depth);
  }
}

/** An RGBA8 image (rows bottom-up, as readPixels gives) as a PNG data URL. */
function pngDataUrl(rgba: Uint8Array, w: number, h: number, flipY: boolean): string {
  const canvas = document.createElement('canvas');
  canvas.width = w;
  canvas.height = h;
  const ctx = canvas.getContext('2d')!;
  const img = ctx.createImageData(w, h);
  for (let y = 0; y < h; y++) img.data.set(rgba.subarray((flipY ? h - 1 - y : y) * w * 4, ((flipY ? h - 1 - y : y) + 1) * w * 4), y * w * 4);
  ctx.putImageData(img, 0, 0);
  return canvas.toDataURL('image/png');
}

/** A cube map as a 2:1 panorama in the ground truth's own layout, exposed and sRGB-encoded. */
function panoramaThumbnail(faces: CubeFaces, n: number, exposureSeconds: number, scale: number, w = 256): string {
  const h = w / 2;
  const px = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) {
    const th = ((y + 0.5) / h) * Math.PI;
    for (let x = 0; x < w; x++) {
      const a = ((x + 0.5) / w - 0.5) * 2 * Math.PI;
      const d = [Math.sin(a) * Math.sin(th), Math.cos(th), -Math.cos(a) * Math.sin(th)];
      const { face, i, j } = directionToTexel(d, n);
      const k = (j * n + i) * 4;
      const f = faces[face]!;
      // Texels mostly ambient fill (alpha < 0.5) are shown darker, so holes are visible.
      const dim = f[k + 3]! >= 0.5 ? 1 : 0.45;
      for (let c = 0; c < 3; c++) px[(y * w + x) * 4 + c] = Math.round(255 * srgbEncode(Math.min(1, f[k + c]! * scale * exposureSeconds * dim)));
      px[(y * w + x) * 4 + 3] = 255;
    }
  }
  return pngDataUrl(px, w, h, false);
}

/** The eval's synthetic session: the scene's panorama, seed and exposure mode, a realistic camera. */
function sessionConfig(spec: EvalSceneSpec, settings: EvalSettings): SyntheticConfig {
  return {
    ...DEFAULT_SYNTHETIC,
    panoramaName: spec.panorama, seed: spec.seed, durationSeconds: settings.durationSeconds, fps: settings.fps,
    width: settings.width, height: settings.height, exposure: spec.exposure, noise: true, encoding: 'jpeg',
    poseError: { ...REALISTIC_POSES, yawDriftDegreesPerMinute: spec.driftDegreesPerMinute ?? REALISTIC_POSES.yawDriftDegreesPerMinute },
    response: spec.response,
  };
}

/** The capture engines on the same frames (their core decisions are identical per camera). */
type Engines = Partial<Record<CapturedMethod, ProbePipeline>> & Record<'hdr-lumicap' | 'hdr-thesis' | 'sdr-thesis', ProbePipeline>;

/** WebXR camera access: no bracket on request, no response. */
const PHONE_CAPABILITIES: SourceCapabilities = { canSetExposure: false, knowsResponse: false };

const isPhone = (m: string) => (PHONE_METHODS as readonly string[]).includes(m);

/** A phone's view of a frame: the same pixels and pose, no exposure time. */
const phoneFrame = (f: Frame): Frame => ({ ...f, exposure: { seconds: 0, iso: 0, source: 'unknown' } });
/** The same with the true pose: a tracker without drift (the drift correction's ceiling). */
const cleanPoseFrame = (f: Frame): Frame => ({ ...phoneFrame(f), worldFromCamera: f.groundTruth!.worldFromCamera });

const quantile = (sorted: number[], q: number) => sorted[Math.min(sorted.length - 1, Math.floor(sorted.length * q))] ?? Number.NaN;

/** The engine's kept images against the synthetic camera's true orientations. */
function orientationAccuracy(engine: ProbePipeline, source: SyntheticSource): OrientationAccuracy | undefined {
  const kept = engine.capture.keptOrientations().filter((k) => source.plan[k.imageId]);
  if (kept.length === 0) return undefined;
  const reported = kept.map((k) => angleBetweenDegrees(k.reported, source.plan[k.imageId]!.truePose.orientation)).sort((a, b) => a - b);
  const used = kept.map((k) => angleBetweenDegrees(k.used, source.plan[k.imageId]!.truePose.orientation)).sort((a, b) => a - b);
  const d = engine.capture.driftState;
  const accuracy: OrientationAccuracy = {
    images: kept.length, reportedMedian: quantile(reported, 0.5), reportedP90: quantile(reported, 0.9), usedMedian: quantile(used, 0.5), usedP90: quantile(used, 0.9),
    registered: d?.registered ?? 0, refused: d?.refused ?? 0, lastRefusal: d?.lastRefusal ?? '',
  };
  if (d) {
    accuracy.trace = driftTraceTruth(engine, source);
    accuracy.byImage = kept.map((k) => {
      const e = quatToRotationVector(quatMultiply(k.used, quatConjugate(source.plan[k.imageId]!.truePose.orientation)));
      return [round(source.plan[k.imageId]!.timestampSeconds), k.registration === 'registered' ? 1 : 0, round(e[1] / DEG), round(e[0] / DEG), round(e[2] / DEG)];
    });
  }
  return accuracy;
}

const DEG = Math.PI / 180;
/** Trace figures to 4 decimals (eval.json's size). */
const round = (v: number) => Math.round(v * 1e4) / 1e4;
const yawDeg = (a: readonly number[], b: readonly number[]) => quatToRotationVector(quatMultiply(a, quatConjugate(b)))[1] / DEG;

/** The drift correction's trace against the synthetic camera's true orientations (OrientationAccuracy.trace). */
function driftTraceTruth(engine: ProbePipeline, source: SyntheticSource): DriftTraceTruth {
  const versions: DriftTraceTruth['versions'] = [];
  const registrations: DriftTraceTruth['registrations'] = [];
  /** Each image's yaw error as placed, per version (degrees). */
  const placed = new Map<number, Map<number, number>>();
  for (const e of engine.capture.driftTrace) {
    if (e.kind === 'version') {
      const errors = new Map<number, number>();
      for (const i of e.images) if (source.plan[i.imageId]) errors.set(i.imageId, yawDeg(i.used, source.plan[i.imageId]!.truePose.orientation));
      placed.set(e.version, errors);
      const list = [...errors.values()];
      versions.push([e.version, e.probe, round(e.t), e.images.length, round(list.length > 0 ? list.reduce((s, v) => s + v, 0) / list.length : Number.NaN)]);
      continue;
    }
    const truth = source.plan[e.imageId];
    if (!truth) continue;
    const offset = yawDeg(truth.truePose.orientation, e.reported);
    const measured = e.measured === null ? null : e.measured[1] / DEG;
    const errors = placed.get(e.version);
    const aligned = errors ? e.shares.reduce((s, [id, w]) => s + w * (errors.get(id) ?? 0), 0) : 0;
    registrations.push([round(e.t), e.version, measured === null ? null : round(measured), e.accepted ? 1 : 0, round(offset), measured === null ? null : round(measured - (offset + aligned)), round(e.uncovered), round(e.thetaAfter / DEG - offset), e.variance ? round(Math.sqrt(e.variance[1]) / DEG) : null]);
  }
  return { registrations, versions };
}

/** The sphere's share inside any image the engine holds at the end, at its true orientation (lab/viewCeiling.ts). */
function keptViewCoverage(engine: ProbePipeline, source: SyntheticSource): number {
  const poses = engine.capture.keptOrientations().flatMap((k) => (source.plan[k.imageId] ? [source.plan[k.imageId]!.truePose] : []));
  return viewCeiling(poses, intrinsicsOf(source.config));
}

/** RMSE of log f^-1 over codes 16..240, per channel. */
function responseLogRmse(table: { r: number[]; g: number[]; b: number[] }, truth: ResponseName): [number, number, number] {
  const t = inverseResponseTables(truth);
  return ([['r', t.r], ['g', t.g], ['b', t.b]] as const).map(([c, tc]) => {
    let sq = 0;
    for (let code = 16; code <= 240; code++) sq += (Math.log(table[c][code]!) - Math.log(tc[code]!)) ** 2;
    return Math.sqrt(sq / 225);
  }) as [number, number, number];
}

/** The phone engine's last radiometry solve against the truth. */
function radiometryAccuracy(core: LumicapCoreModule, engine: ProbePipeline, source: SyntheticSource, truth: ResponseName): RadiometryAccuracy | undefined {
  const state = engine.capture.radiometryState;
  const solve = state?.lastSolve;
  if (!state || !solve?.ok || solve.ids.length === 0) return undefined;
  const t0 = source.plan[solve.ids[0]!]!.exposureSeconds;
  const e0 = solve.logExposures[0]!;
  const errors = solve.ids.map((id, k) => Math.abs(Math.exp(solve.logExposures[k]! - e0) / (source.plan[id]!.exposureSeconds / t0) - 1)).sort((a, b) => a - b);
  const table = core.responseInverseTable(solve.response);
  return {
    images: solve.ids.length,
    exposureErrorMedian: errors[Math.floor(errors.length / 2)]!,
    exposureErrorP90: errors[Math.min(errors.length - 1, Math.floor(errors.length * 0.9))]!,
    responseLogRmse: typeof table === 'string' ? [Number.NaN, Number.NaN, Number.NaN] : responseLogRmse(table, truth),
    responseSolved: solve.responseSolved,
    message: solve.message,
  };
}

interface CaptureRun {
  kept: number;
  timeline: Array<[number, number]>;
  firstBuildSeconds: number | null;
  coverage80Seconds: number | null;
}

/** Plays every frame through the engines and tracks lumicap's progress at the object's place. */
async function captureSession(source: SyntheticSource, engines: Engines, anchor: readonly number[], spec: EvalSceneSpec, log: (s: string) => void): Promise<CaptureRun> {
  const ours = engines['hdr-lumicap'];
  const run: CaptureRun = { kept: 0, timeline: [], firstBuildSeconds: null, coverage80Seconds: null };
  const keptBy: Record<string, number> = {};
  for (let i = 0; i < source.frameCount; i++) {
    const frame = await source.frame(i);
    const phone = phoneFrame(frame);
    for (const [name, engine] of Object.entries(engines)) {
      const input = name === 'hdr-lumicap-phone-clean-poses' ? cleanPoseFrame(frame) : isPhone(name) ? phone : frame;
      const d = engine.onFrame(input, isPhone(name) ? PHONE_CAPABILITIES : source.capabilities);
      // Each registration and radiometry solve applied before the next frame: the figures do not depend on the worker's timing.
      await engine.capture.settleDrift();
      await engine.capture.settleRadiometry();
      if (engine === ours && d.keep) run.kept++;
      if (d.keep) keptBy[name] = (keptBy[name] ?? 0) + 1;
    }
    releaseFrame(frame);
    const t = frame.timestampSeconds;
    const near = ours.nearestProbes(anchor[0]!, anchor[2]!, 1)[0];
    const seen = near ? ours.capture.scheduler.probeInfo(near.probe)?.seenSolidAngleFraction ?? 0 : 0;
    run.timeline.push([t, seen]);
    if (run.firstBuildSeconds === null && ours.litProbes().length > 0) run.firstBuildSeconds = t;
    if (run.coverage80Seconds === null && seen >= 0.8) run.coverage80Seconds = t;
    if (i % 100 === 99) log(`  ${spec.id}: frame ${i + 1}/${source.frameCount}`);
  }
  for (const engine of Object.values(engines)) {
    await engine.capture.settleRadiometry(true); // the last images solved, as the first version did in finishPendingWork
    engine.capture.finishPendingWork();
  }
  log(`  ${spec.id}: kept and built per engine: ${Object.entries(engines).map(([name, e]) => `${name} ${keptBy[name] ?? 0} kept, probes [${e.capture.builtProbes().map((b) => b.probe).join(' ')}]`).join('; ')}`);
  return run;
}

interface MethodMap {
  faces: CubeFaces;
  /** The map holds captured data (coverage in alpha); false: a fixed environment. */
  dataCoverage: boolean;
  /** The probe the map is of (-1: a fixed environment). */
  probe: number;
}

/** Every method's radiance map of the evaluated probe (null: the engine built none). */
function methodMaps(gpu: GpuContext, engines: Engines, anchor: readonly number[], truth: CubeFaces, n: number, meteredSeconds: number): Record<MethodName, MethodMap | null> {
  const gl = gpu.gl;
  const staticCube = createCubeTarget(gl, n, gl.RGBA32F, 'static');
  const pass = new EquirectToCubePass(gpu, neutralPanorama());
  pass.run(staticCube);
  pass.dispose();
  const staticFaces = readFaces(gl, staticCube);
  disposeTarget(gl, staticCube);
  // Each engine is scored on the map that would light the object: its own built probe
  // nearest the object (the same probe for engines that kept the same images).
  const captured = (name: CapturedMethod): MethodMap | null => {
    const engine = engines[name];
    if (!engine) return null;
    const built = new Set(engine.capture.builtProbes().map((b) => b.probe));
    const own = engine.nearestProbes(anchor[0]!, anchor[2]!, 64).find((p) => built.has(p.probe))?.probe ?? -1;
    const m = engine.capture.probeMaps(own);
    return m?.radiance ? { faces: readFaces(gl, m.radiance), dataCoverage: true, probe: own } : null;
  };
  // Fill rows: the same probe re-extracted with each fill from its kept images.
  const fillRows = {} as Record<MethodName, MethodMap | null>;
  for (const name of FILL_ROW_ENGINES) {
    const engine = engines[name];
    const own = captured(name);
    for (const fill of FILL_ROWS) {
      const method = `${name}/fill-${fill}` as MethodName;
      fillRows[method] = null;
      if (!engine || !own) continue;
      const cube = createCubeTarget(gl, n, gl.RGBA16F, `fill row ${fill}`);
      engine.capture.previewFill(own.probe, fill, cube);
      fillRows[method] = { faces: readFaces(gl, cube), dataCoverage: true, probe: own.probe };
      disposeTarget(gl, cube);
    }
  }
  return {
    ...fillRows,
    static: { faces: staticFaces, dataCoverage: false, probe: -1 },
    ambient: { faces: constantFaces(n, solidAngleMean(truth, n), 1), dataCoverage: false, probe: -1 },
    'oracle-16-srgb8': { faces: oracleFaces(truth, n, meteredSeconds), dataCoverage: true, probe: -1 },
    'sdr-thesis': captured('sdr-thesis'),
    'hdr-thesis': captured('hdr-thesis'),
    'hdr-lumicap': captured('hdr-lumicap'),
    'hdr-lumicap-sources-off': captured('hdr-lumicap-sources-off'),
    'sdr-thesis-phone': captured('sdr-thesis-phone'),
    'hdr-t1-phone': captured('hdr-t1-phone'),
    'hdr-lumicap-phone-srgb-prior': captured('hdr-lumicap-phone-srgb-prior'),
    'hdr-lumicap-phone': captured('hdr-lumicap-phone'),
    'hdr-lumicap-phone-drift-off': captured('hdr-lumicap-phone-drift-off'),
    'hdr-lumicap-phone-clean-poses': captured('hdr-lumicap-phone-clean-poses'),
  };
}

interface Lit {
  irradiance: Array<[number, number, number]>;
  levels: CubeFaces[];
  rendered: Rendered;
}

/**
 * What a map gives the object: SH9 irradiance over the dense normals, the specular light
 * at roughness 0.25 and 0.5 as shading reads it (faces of n / 2 and n / 4 texels) and the
 * renders.
 */
function lightMap(gpu: GpuContext, ibl: IblProcessor, bench: ObjectBench, faces: CubeFaces, n: number, scale: number, renderExposure: number): Lit {
  const gl = gpu.gl;
  const cube = uploadCube(gl, faces, n, scale);
  const lighting = ibl.process(cube, null);
  const sh = ibl.readSh9(lighting);
  const irradiance = NORMALS.map((nn) => sh9Irradiance(sh, nn));
  const levels = ([[0.25, n >> 1], [0.5, n >> 2]] as const).map(([r, g]) => gridToFaces(sampleSpecularGrid(gpu, lighting, g, [r])[0]!, g));
  const rendered = bench.render(lighting, ibl.brdfLut, renderExposure);
  ibl.release(lighting);
  disposeTarget(gl, cube);
  return { irradiance, levels, rendered };
}

/** A (6 grid) x grid sample image (lab/gridSample.ts) as six grid-texel faces. */
function gridToFaces(samples: Float32Array, grid: number): CubeFaces {
  return Array.from({ length: 6 }, (_, f) => {
    const face = new Float32Array(grid * grid * 4);
    for (let j = 0; j < grid; j++) face.set(samples.subarray((j * 6 * grid + f * grid) * 4, (j * 6 * grid + f * grid + grid) * 4), j * grid * 4);
    return face;
  });
}

/** One method's figures against the truth (the metrics are defined in tools/eval/report.ts). */
function scoreMethod(method: MethodName, m: MethodMap, truth: CubeFaces, reference: Lit, n: number, light: (faces: CubeFaces, scale: number) => Lit): { result: MethodResult; lit: Lit } {
  const faces = m.faces;
  const covered = compareCubes(faces, truth, n);
  const sphereFaces = faces.map((f) => {
    const g = f.slice();
    for (let t = 3; t < g.length; t += 4) g[t] = 1;
    return g;
  });
  // Scale: fitted over covered texels (the issue's definition); over the whole sphere
  // for maps without data (static, ambient).
  const scale = m.dataCoverage && covered.coverage > 0 ? covered.scale : compareCubes(sphereFaces, truth, n).scale;
  const sphere = compareCubes(sphereFaces, truth, n, { scale });
  const coveredAtScale = compareCubes(faces, truth, n, { scale });
  const lit = light(faces, scale);
  let sq = 0;
  let ref = 0;
  lit.irradiance.forEach((e, k) => e.forEach((v, c) => ((sq += (v - reference.irradiance[k]![c]!) ** 2), (ref += reference.irradiance[k]![c]! ** 2))));
  const result: MethodResult = {
    method,
    probe: m.probe,
    coverage: m.dataCoverage ? covered.coverage : 0,
    radianceLogRmse: m.dataCoverage && covered.coverage > 0 ? coveredAtScale.logRmse : null,
    radianceLogRmseSphere: sphere.logRmse,
    scale,
    irradianceRelRmse: Math.sqrt(sq / ref),
    specularRelRmse: { r025: relativeRmse(lit.levels[0]!, reference.levels[0]!, n >> 1), r050: relativeRmse(lit.levels[1]!, reference.levels[1]!, n >> 2) },
    renderDb: { spheres: objectRmsDb(lit.rendered.spheres, reference.rendered.spheres).db, lantern: objectRmsDb(lit.rendered.lantern, reference.rendered.lantern).db },
    peakRatio: sphere.peakRatio,
  };
  return { result, lit };
}

/** The ground truth at the eval's face size, float32 (a window or sun can exceed half float). */
function truthFaces(gpu: GpuContext, source: SyntheticSource, n: number): CubeFaces {
  const gl = gpu.gl;
  const cube = createCubeTarget(gl, n, gl.RGBA32F, 'truth', Math.log2(n) + 1);
  const toCube = new EquirectToCubePass(gpu, source.panorama);
  toCube.run(cube, source.config.radianceScale);
  toCube.dispose();
  const faces = readFaces(gl, cube);
  disposeTarget(gl, cube);
  return faces;
}

/** The evaluated probe's clipped sources against the truth's brightest texel. */
function clippedSummary(c: ClippedSourcesOfBuild | null, truth: CubeFaces, n: number): SceneResult['clippedSources'] {
  if (!c) return null;
  let best = -1;
  let peak: readonly number[] = [0, 1, 0];
  truth.forEach((face, f) => {
    for (let t = 0; t < n * n; t++) {
      const l = luminance(face[t * 4]!, face[t * 4 + 1]!, face[t * 4 + 2]!);
      if (l > best) (best = l), (peak = texelDirection(f, t % n, Math.floor(t / n), n));
    }
  });
  const modelled = c.sources.filter((x) => x.modelled);
  const main = [...modelled].sort((a, b) => luminance(...b.energy) - luminance(...a.energy))[0];
  const cos = main ? main.direction[0] * peak[0]! + main.direction[1] * peak[1]! + main.direction[2] * peak[2]! : Number.NaN;
  return {
    clippedTexels: c.clippedTexels, regions: c.sources.length, modelled: modelled.length,
    mainDirectionErrorDegrees: main ? (Math.acos(Math.min(1, cos)) * 180) / Math.PI : null,
    notes: c.sources.slice(0, 4).map((x) => `${x.equivalentRadiusDegrees.toFixed(2)} deg: ${x.modelled ? `energy x${(luminance(...x.energy) / Math.max(1e-30, luminance(...x.measuredEnergy))).toFixed(2)}, fit ${x.fitRelativeRms.toFixed(3)}` : x.note}${x.modelled && x.note ? ` (${x.note})` : ''}`),
  };
}

/**
 * lumicap's evaluated probes as the page exports them (the scene's exposure scale: the
 * synthetic camera's measured times, the phone engine's from the pixels), beside the truth
 * as a Radiance panorama in the same convention.
 */
async function exportFiles(gpu: GpuContext, engines: Engines, maps: Record<MethodName, MethodMap | null>, truth: CubeFaces, n: number): Promise<NonNullable<SceneResult['exports']>> {
  const out: NonNullable<SceneResult['exports']> = {
    truth: [{ name: 'truth.hdr', base64: toBase64(encodeRadianceHdr(cubeToEquirect(truth, n), 4 * n, 2 * n, { comments: ['the ground truth: the panorama the synthetic camera rendered, as a cube and back'] })) }],
  };
  for (const method of ['hdr-lumicap', 'hdr-lumicap-phone'] as const) {
    const engine = engines[method];
    const probe = maps[method]?.probe ?? -1;
    if (!engine || probe < 0) continue;
    const files = await probeFiles(snapshotProbe(gpu.gl, engine, probe, method === 'hdr-lumicap' ? 'measured' : 'estimated'));
    out[method] = files.map((f) => ({ name: f.name, base64: toBase64(f.bytes) }));
  }
  return out;
}

export async function runEvalScene(gpu: GpuContext, core: LumicapCoreModule, spec: EvalSceneSpec, settings: EvalSettings, log: (s: string) => void = () => {}): Promise<SceneResult> {
  const started = performance.now();
  const n = settings.faceSize;
  const source = await SyntheticSource.create(gpu, sessionConfig(spec, settings), spec.trajectory);
  const ibl = new IblProcessor(gpu, undefined, settings.compactSources ?? 'lights');
  // Builds finish a fixed number of frames after their extraction, not once the GPU has
  // passed the read's fence (the app's way): the figures do not depend on the GPU's timing.
  const deterministic = { extractionReadFrames: EVAL_EXTRACTION_READ_FRAMES, radiometryThread: settings.radiometryThread ?? 'worker', driftModel: settings.driftModel ?? 'graph' };
  const engines: Engines = {
    'hdr-lumicap': new ProbePipeline(gpu, core, ibl, source.cameraResponse, { ...deterministic, faceSize: n }),
    'hdr-thesis': new ProbePipeline(gpu, core, ibl, source.cameraResponse, { ...deterministic, faceSize: n, ...THESIS_HDR }),
    'sdr-thesis': new ProbePipeline(gpu, core, ibl, source.cameraResponse, { ...deterministic, faceSize: n, ...THESIS_SDR }),
    'hdr-lumicap-sources-off': new ProbePipeline(gpu, core, ibl, source.cameraResponse, { ...deterministic, faceSize: n, clippedSources: 'off' }),
  };
  let calibration: SceneResult['calibration'] = null;
  if (spec.exposure === 'auto') {
    // The phone's device calibration: a bracket of a still view, as the app takes before AR.
    const bracket = source.renderCalibrationBracket();
    const cal = calibrateBracketCurve(core, bracket);
    calibration = { ok: cal.ok, message: cal.message, responseLogRmse: cal.ok ? responseLogRmse(cal.inverse, spec.response) : [Number.NaN, Number.NaN, Number.NaN] };
    if (!cal.ok) log(`  ${spec.id}: bracket calibration failed: ${cal.message}`);
    engines['sdr-thesis-phone'] = new ProbePipeline(gpu, core, ibl, null, { ...deterministic, faceSize: n, ...THESIS_SDR });
    engines['hdr-t1-phone'] = new ProbePipeline(gpu, core, ibl, null, { ...deterministic, faceSize: n, radiometry: 'none' });
    engines['hdr-lumicap-phone-srgb-prior'] = new ProbePipeline(gpu, core, ibl, null, { ...deterministic, faceSize: n, radiometry: 'pixels', responsePrior: null });
    engines['hdr-lumicap-phone'] = new ProbePipeline(gpu, core, ibl, null, { ...deterministic, faceSize: n, radiometry: 'pixels', responsePrior: cal.ok ? cal.model : null });
    engines['hdr-lumicap-phone-drift-off'] = new ProbePipeline(gpu, core, ibl, null, { ...deterministic, faceSize: n, radiometry: 'pixels', responsePrior: cal.ok ? cal.model : null, driftCorrection: false });
    engines['hdr-lumicap-phone-clean-poses'] = new ProbePipeline(gpu, core, ibl, null, { ...deterministic, faceSize: n, radiometry: 'pixels', responsePrior: cal.ok ? cal.model : null, driftCorrection: false });
  }
  const ours = engines['hdr-lumicap'];
  // The object's place, as the app chooses it: on the floor, 1 m ahead of the first pose.
  const anchor = floorAhead(source.plan[0]!.reportedPose).anchor;
  const run = await captureSession(source, engines, anchor, spec, log);
  // The probe that lights the object at the end: the nearest built one.
  const built = new Set(ours.capture.builtProbes().map((m) => m.probe));
  const evaluatedProbe = ours.nearestProbes(anchor[0], anchor[2], 64).find((p) => built.has(p.probe))?.probe ?? -1;

  const truth = truthFaces(gpu, source, n);
  const meteredSeconds = [...source.plan.map((p) => p.exposureSeconds)].sort((a, b) => a - b)[Math.floor(source.plan.length / 2)]!;
  const renderExposure = 0.18 / luminance(...solidAngleMean(truth, n));
  const maps = methodMaps(gpu, engines, anchor, truth, n, meteredSeconds);

  const bench = await ObjectBench.create(gpu, core, settings.renderSize);
  const light = (faces: CubeFaces, scale: number) => lightMap(gpu, ibl, bench, faces, n, scale, renderExposure);
  const reference = light(truth, 1);
  const images: Record<string, string> = {};
  const thumbnails = (name: string, faces: CubeFaces, scale: number, lit: Lit) => {
    if (!settings.thumbnails) return;
    images[`${name}-map`] = panoramaThumbnail(faces, n, renderExposure, scale);
    images[`${name}-spheres`] = pngDataUrl(lit.rendered.spheres, 4 * settings.renderSize, settings.renderSize, true);
    images[`${name}-lantern`] = pngDataUrl(lit.rendered.lantern, settings.renderSize, settings.renderSize, true);
  };
  thumbnails('truth', truth, 1, reference);
  const methods: MethodResult[] = [];
  for (const method of METHODS) {
    const m = maps[method];
    if (!m) {
      const e = engines[method as CapturedMethod];
      if (e) log(`  ${spec.id}: ${method} built no probe`);
      continue;
    }
    const { result, lit } = scoreMethod(method, m, truth, reference, n, light);
    const engine = engines[method as CapturedMethod];
    if (engine && isPhone(method)) {
      const accuracy = radiometryAccuracy(core, engine, source, spec.response);
      if (accuracy) result.radiometry = accuracy;
    }
    const orientation = engine && engine.capture.options.mode === 'hdr' ? orientationAccuracy(engine, source) : undefined;
    if (orientation) result.orientation = orientation;
    if (engine && !method.includes('/')) result.keptViewCoverage = keptViewCoverage(engine, source);
    methods.push(result);
    thumbnails(method, m.faces, result.scale, lit);
  }
  const exports = settings.exportProbes ? await exportFiles(gpu, engines, maps, truth, n) : undefined;
  const result: SceneResult = {
    exports,
    spec, settings, frames: source.frameCount, keptImages: run.kept, probesCreated: ours.capture.scheduler.probeCount(), probesBuilt: built.size, evaluatedProbe,
    builds: ours.capture.completedBuilds.length, firstBuildSeconds: run.firstBuildSeconds, coverage80Seconds: run.coverage80Seconds, viewCeiling: viewCeiling(source.plan.map((p) => p.truePose), intrinsicsOf(source.config)), timeline: run.timeline, calibration, methods,
    clippedSources: clippedSummary(ours.capture.probeMaps(evaluatedProbe)?.clipped ?? null, truth, n), images,
    wallSeconds: (performance.now() - started) / 1000,
  };
  bench.dispose();
  for (const engine of Object.values(engines)) engine.dispose();
  ibl.dispose();
  source.dispose();
  return result;
}
