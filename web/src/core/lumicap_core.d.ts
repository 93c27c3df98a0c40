// Hand-written declaration of the embind API in wasm-core/bindings/jsbindings.cpp.
// coreModule.ts lists every function name of LumicapCoreModule in an object the compiler
// checks against this interface (no name missing, none extra), and the loader checks that
// the wasm module has each of them.

export interface BuildInfo {
  coreVersion: string;
  opencvVersion: string;
  compiler: string;
  buildType: 'release' | 'debug';
  target: 'wasm32' | 'native';
}

/** OpenCV's MOTION_TRANSLATION (0), EUCLIDEAN (1), AFFINE (2), HOMOGRAPHY (3); see motionModel.ts. */
export type MotionModelValue = 0 | 1 | 2 | 3;

export interface EccResult {
  ok: boolean;
  correlation: number;
  /** 3x3 row-major warp: input(warp * x) ~ template(x), pixel coordinates. */
  warp: number[];
  /** Empty when ok. */
  error: string;
}

export interface LumicapCoreModule {
  buildInfo(): BuildInfo;
  /** Grey images in [0, 1], row-major width*height floats each. */
  alignEcc(
    templatePixels: Float32Array,
    inputPixels: Float32Array,
    width: number,
    height: number,
    motion: MotionModelValue,
    maxIterations: number,
    epsilon: number,
  ): EccResult;
}

export interface LumicapCoreFactoryOptions {
  wasmBinary?: ArrayBuffer | Uint8Array;
  locateFile?: (path: string, prefix: string) => string;
  print?: (text: string) => void;
  printErr?: (text: string) => void;
}

export type LumicapCoreFactory = (options?: LumicapCoreFactoryOptions) => Promise<LumicapCoreModule>;

// ---- Capture scheduler (wasm-core/include/lumicap/capture_scheduler.h) ----

export interface SchedulerConfig {
  spacingMetres: number;
  captureRadiusMetres: number;
  reachAngleDegrees: number;
  imagesPerCone: number;
  minIntervalSeconds: number;
  firstBuildReadyCones: number;
  rebuildNewReadyCones: number;
  bracketStopsEv: number;
}

export interface FrameLayout {
  input: string[];
  output: string[];
}

export interface ProbeInfo {
  probe: number;
  cell: [number, number];
  centre: [number, number, number];
  readyCones: number;
  keptImages: number;
  conesWithImages: number;
  seenSolidAngleFraction: number;
  built: boolean;
  needsBuild: boolean;
  buildCount: number;
  readyByCone: number[];
}

export interface PlannedImage {
  cone: number;
  imageId: number;
  timestampSeconds: number;
  position: [number, number, number];
  /** x, y, z, w */
  orientation: [number, number, number, number];
  /** fx, fy, cx, cy, width, height */
  intrinsics: [number, number, number, number, number, number];
  exposureSeconds: number;
  exposureSource: number;
}

export interface ProbeDistance {
  probe: number;
  horizontalDistance: number;
}

export interface CaptureSchedulerHandle {
  inputView(): Float64Array;
  outputView(): Float64Array;
  /** Reads the input view, writes the output view, returns the status code. */
  onFrame(): number;
  probeCount(): number;
  probeInfo(probe: number): ProbeInfo | null;
  pendingBuilds(): number[];
  buildPlan(probe: number): PlannedImage[];
  markBuilt(probe: number): boolean;
  nearestProbes(x: number, z: number, k: number): ProbeDistance[];
  serialize(): Uint8Array;
  /** Empty string on success, else why the bytes were rejected (state unchanged). */
  deserialize(bytes: Uint8Array): string;
  delete(): void;
}

/** The numbering of the core's enums that cross into JavaScript as numbers (enumValues()). */
export interface CoreEnums {
  ExposureSource: Record<'unknown' | 'metadata' | 'requested', number>;
  MotionModel: Record<'Translation' | 'Euclidean' | 'Affine' | 'Homography', MotionModelValue>;
  FrameStatus: { Ok: number };
}

export interface LumicapCoreModule {
  enumValues(): CoreEnums;
  defaultSchedulerConfig(): SchedulerConfig;
  validateSchedulerConfig(config: SchedulerConfig): string;
  frameLayout(): FrameLayout;
  frameStatusText(status: number): string;
  /** 54 x 3 numbers: unit directions of the direction cones. */
  coneDirections(): number[];
  coneCoveringRadiusDegrees(): number;
  /** The core's cube-face table: the (unnormalised) direction of face point (s, t). */
  cubeFaceDirection(face: number, s: number, t: number): [number, number, number];
  CaptureScheduler: new (config: SchedulerConfig) => CaptureSchedulerHandle;
}

// ---- glTF (wasm-core/include/lumicap/gltf_model.h) ----

export interface GltfTextureRef {
  /** Index into GltfSceneData.images, -1 for none. */
  image: number;
  texCoord: number;
}

export interface GltfMaterialData {
  name: string;
  baseColorFactor: [number, number, number, number];
  baseColorTexture: GltfTextureRef;
  metallicFactor: number;
  roughnessFactor: number;
  metallicRoughnessTexture: GltfTextureRef;
  normalTexture: GltfTextureRef;
  normalScale: number;
  occlusionTexture: GltfTextureRef;
  occlusionStrength: number;
  emissiveTexture: GltfTextureRef;
  emissiveFactor: [number, number, number];
  /** glTF's own spelling (material.alphaMode). */
  alphaMode: GltfAlphaMode;
  alphaCutoff: number;
  doubleSided: boolean;
}

export type GltfAlphaMode = 'OPAQUE' | 'MASK' | 'BLEND';

export interface GltfPrimitiveData {
  positions: Float32Array;
  normals: Float32Array;
  tangents: Float32Array;
  texcoords: Float32Array;
  indices: Uint32Array;
  material: number;
  /** Column-major 4x4. */
  worldFromModel: number[];
  tangentsDerived: boolean;
}

export interface GltfSceneData {
  /** Empty on success. */
  error: string;
  warnings: string[];
  primitives: GltfPrimitiveData[];
  materials: GltfMaterialData[];
  images: Array<{ name: string; mimeType: string; bytes: Uint8Array }>;
  boundsMin: [number, number, number];
  boundsMax: [number, number, number];
}

export interface LumicapCoreModule {
  /** names[i] is the URI (as written in the .gltf) of files[i]. */
  loadGltf(main: Uint8Array, binary: boolean, names: string[], files: Uint8Array[]): GltfSceneData;
}
