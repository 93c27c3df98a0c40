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

/** wasm-core/include/lumicap/rotation_registration.h */
export interface RotationRegistrationResult {
  /** False: rejected (textureless, no match, too little map data) or bad input; see error. */
  ok: boolean;
  error: string;
  /** Quaternion x, y, z, w in OpenCV camera axes: worldFromCamera = worldFromRendered * rotation. */
  rotation: [number, number, number, number];
  angleDegrees: number;
  correlation: number;
  /** Fraction of the camera image on map data. */
  overlap: number;
  /** RMS grey change per degree about the worst-observed axis (texture). */
  greyPerDegree: number;
  /** Error covariance of the rotation (rad^2, camera-frame rotation vector, OpenCV axes, row-major 3 x 3): rotation_registration.h. */
  covariance: number[];
}

export interface EccResult {
  ok: boolean;
  correlation: number;
  /** 3x3 row-major warp: input(warp * x) ~ template(x), pixel coordinates. */
  warp: number[];
  /** Empty when ok. */
  error: string;
}

export interface LumicapCoreModule {
  /** The wasm heap (grows, never shrinks): its length is the heap's size in bytes. */
  readonly HEAPU8: Uint8Array;
  buildInfo(): BuildInfo;
  /** Grey images in [0, 1], row-major width*height floats each. */
  /** Clipped light sources of a cube map (wasm-core/include/lumicap/clipped_sources.h). */
  estimateClippedSources(rgba: Float32Array, clipped: Uint8Array, faceSize: number, options: ClippedSourceOptions): ClippedSourcesResult;
  /** Camera and map grey (width*height each), map mask (nonzero = data), OpenCV-convention intrinsics (pixel centres at integers). */
  registerRotation(camera: Float32Array, map: Float32Array, mask: Uint8Array, width: number, height: number, fx: number, fy: number, cx: number, cy: number): RotationRegistrationResult;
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

export interface ClippedSourceOptions {
  circumsolarRatio?: number;
  compactRadiusDegrees?: number;
  maxTexelRadiance?: number;
}

export interface ClippedSource {
  direction: [number, number, number];
  regionSolidAngle: number;
  equivalentRadiusDegrees: number;
  /** The region's texels over the seen texels within its reach (1: one solid patch; patchy regions are not modelled). */
  solidity: number;
  /** false: the clip level (a lower bound) was kept; note says why. */
  modelled: boolean;
  clipLevel: [number, number, number];
  discRadiance: [number, number, number];
  energy: [number, number, number];
  measuredEnergy: [number, number, number];
  rings: number;
  fitRelativeRms: number;
  texelsChanged: number;
  note: string;
}

/** error set: bad sizes, nothing estimated. */
export interface ClippedSourcesResult {
  error?: string;
  sources?: ClippedSource[];
  /** The map with the estimate in its clipped channels (a copy). */
  rgba?: Float32Array;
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
  /** Keep frames outside the capture radius as far frames of their cell's probe (false: the thesis's strict radius, 3.3.2). */
  farFieldFrames: boolean;
  /** Unknown exposure, full cone: a frame replaces the oldest Unknown image this many seconds older (>= 0; Infinity: never). */
  refreshSeconds: number;
  /** Never-built probe: first build due with at least one ready cone this many seconds after its first kept image, before N ready cones (>= 0; Infinity: N only). */
  firstBuildSeconds: number;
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
  /** Images kept per cone (54). */
  imagesByCone: number[];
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
  /** Horizontal distance to the probe's centre when kept, metres (> captureRadiusMetres: a far image). */
  distanceMetres: number;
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
  /** After a radiometry solve: kept images' natural-log exposures (source estimated); returns how many changed. */
  setEstimatedExposures(ids: number[], logExposures: number[]): number;
  /** Drops a probe's kept images (ids returned) but keeps its builds: it can collect new ones and rebuild. */
  forgetImages(probe: number): number[];
  nearestProbes(x: number, z: number, k: number): ProbeDistance[];
  serialize(): Uint8Array;
  /** Empty string on success, else why the bytes were rejected (state unchanged). */
  deserialize(bytes: Uint8Array): string;
  delete(): void;
}

/** The numbering of the core's enums that cross into JavaScript as numbers (enumValues()). */
export interface CoreEnums {
  ExposureSource: Record<'unknown' | 'metadata' | 'requested' | 'estimated', number>;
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
  /** 0 or 1: TEXCOORD_0 or TEXCOORD_1 (KHR_texture_transform's texCoord applied). */
  texCoord: number;
  /** The texture's sampler, as GL enums (REPEAT 10497 when the file names none). */
  wrapS: number;
  wrapT: number;
  /** -1 when the file names none (the renderer's default: trilinear). */
  minFilter: number;
  magFilter: number;
  /** KHR_texture_transform as a column-major 3x3 affine map of the UVs (identity when none). */
  uvFromTexcoord: number[];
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
  /** KHR_materials_emissive_strength (1 when absent). */
  emissiveStrength: number;
  /** KHR_materials_ior (1.5 when absent): a dielectric's F0 = ((ior - 1) / (ior + 1))^2. */
  ior: number;
  /**
   * KHR_materials_specular (1, no texture, white when absent): a dielectric's F0 =
   * min(F0(ior) colour, 1) strength and F90 = strength, strength = specularStrength x
   * texture A, colour = specularColorFactor x texture RGB (sRGB).
   */
  specularStrength: number;
  specularStrengthTexture: GltfTextureRef;
  specularColorFactor: [number, number, number];
  specularColorTexture: GltfTextureRef;
  /** KHR_materials_clearcoat (0 when absent): strength x texture R, roughness x texture G, the coat's own normal map. */
  clearcoatFactor: number;
  clearcoatTexture: GltfTextureRef;
  clearcoatRoughnessFactor: number;
  clearcoatRoughnessTexture: GltfTextureRef;
  clearcoatNormalTexture: GltfTextureRef;
  clearcoatNormalScale: number;
  /** KHR_materials_sheen (colour 0 when absent): colour x texture RGB (sRGB), roughness x texture A. */
  sheenColorFactor: [number, number, number];
  sheenColorTexture: GltfTextureRef;
  sheenRoughnessFactor: number;
  sheenRoughnessTexture: GltfTextureRef;
  /** KHR_materials_transmission (0 when absent): factor x texture R. */
  transmissionFactor: number;
  transmissionTexture: GltfTextureRef;
  /** KHR_materials_volume: thickness (mesh units, 0: thin-walled) = factor x texture G; attenuation to the colour after the distance (world units, 0: infinite). */
  thicknessFactor: number;
  thicknessTexture: GltfTextureRef;
  attenuationDistance: number;
  attenuationColor: [number, number, number];
  /** KHR_materials_unlit: the base colour shown as is, no lighting. */
  unlit: boolean;
  /**
   * KHR_materials_pbrSpecularGlossiness: baseColorFactor / baseColorTexture hold its
   * diffuse, metallicRoughnessTexture its specular-glossiness texture (RGB sRGB, A linear).
   */
  specularGlossiness: boolean;
  specularFactor: [number, number, number];
  glossinessFactor: number;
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
  /** TEXCOORD_1; empty when the primitive has none. */
  texcoords1: Float32Array;
  /** COLOR_0 as linear RGBA; empty when the primitive has none. */
  colors: Float32Array;
  indices: Uint32Array;
  material: number;
  /** Column-major 4x4. */
  worldFromModel: number[];
  tangentsDerived: boolean;
  /** The node that places this instance (GltfSceneData.nodes). */
  node: number;
  /** Its skin (GltfSceneData.skins), -1 for none. */
  skin: number;
  /** JOINTS_0 and WEIGHTS_0, 4 per vertex; empty without a skin. */
  joints: Float32Array;
  weights: Float32Array;
  /** Morph targets' deltas, 3 per vertex, one array per target (normals empty when the target has none). */
  targetPositions: Float32Array[];
  targetNormals: Float32Array[];
}

/** A node's rest transform (glTF 2.0, 3.5.3) and parent, for posing. */
export interface GltfNodeData {
  parent: number;
  translation: [number, number, number];
  /** Quaternion x, y, z, w. */
  rotation: [number, number, number, number];
  scale: [number, number, number];
  /** Column-major; when set, the node is not animated and T, R, S are unused. */
  matrix: number[] | null;
  /** Its mesh's morph weights at rest. */
  weights: number[];
}

export interface GltfSkinData {
  joints: number[];
  /** 16 per joint, column-major. */
  inverseBindMatrices: Float32Array;
}

export interface GltfAnimationChannelData {
  node: number;
  path: 'translation' | 'rotation' | 'scale' | 'weights';
  interpolation: 'STEP' | 'LINEAR' | 'CUBICSPLINE';
  /** Values per key (times 3 for CUBICSPLINE: in-tangent, value, out-tangent). */
  components: number;
  /** Seconds, increasing. */
  times: Float32Array;
  values: Float32Array;
}

export interface GltfAnimationData {
  name: string;
  durationSeconds: number;
  channels: GltfAnimationChannelData[];
}

export interface GltfSceneData {
  /** Empty on success. */
  error: string;
  warnings: string[];
  primitives: GltfPrimitiveData[];
  materials: GltfMaterialData[];
  images: Array<{ name: string; mimeType: string; bytes: Uint8Array }>;
  nodes: GltfNodeData[];
  skins: GltfSkinData[];
  animations: GltfAnimationData[];
  boundsMin: [number, number, number];
  boundsMax: [number, number, number];
}

export interface LumicapCoreModule {
  /** names[i] is the URI (as written in the .gltf) of files[i]. */
  loadGltf(main: Uint8Array, binary: boolean, names: string[], files: Uint8Array[]): GltfSceneData;
}

// ---- Radiometry (wasm-core/include/lumicap/radiometry.h, bracket_calibration.h) ----

/** Per channel g_c(y) = log f_c^-1(y) = log(y) sum_k a[c][k] y^k (Ng et al. 2007 form on f^-1). */
export interface ResponseModelData {
  terms: number;
  a: [number[], number[], number[]];
}

/** f^-1 per channel at the 256 codes. */
export interface ResponseTableData {
  r: number[];
  g: number[];
  b: number[];
}

export interface RadiometryOptionsData {
  solveResponse?: boolean;
  /** The prior that fixes the exponential ambiguity (sRGB, or a bracket calibration). */
  prior?: ResponseModelData;
  minExposureSpanStops?: number;
  robust?: boolean;
}

export interface RadiometrySolution {
  ok: boolean;
  message: string;
  ids: number[];
  /** Natural log of each image's exposure, relative (log t = 0 for the first image of its component). */
  logExposures: number[];
  components: number[];
  /** Per image, the pairs with usable samples it took part in (0: not connected, not used by estimates). */
  imagePairs: number[];
  /** Per image, whether its exposure was given (fixed), not estimated. */
  known: boolean[];
  response: ResponseModelData;
  responseSolved: boolean;
  scaleFromData: boolean;
  exposureSpanStops: number;
  pairs: number;
  rejectedPairs: number;
  samples: number;
  residualRms: number;
  componentCount: number;
}

export interface ExposureEstimateData {
  ok: boolean;
  message: string;
  logExposure: number;
  overlappingImages: number;
  samples: number;
}

export interface RadiometryStoreHandle {
  /** pose [px, py, pz, qx, qy, qz, qw], intrinsics [fx, fy, cx, cy, w, h] of the RGB8 thumbnail; '' or why refused. */
  addImage(id: number, pose: number[], intrinsics: number[], rgb: Uint8Array, width: number, height: number, knownSeconds: number, group: number): string;
  removeImage(id: number): boolean;
  hasImage(id: number): boolean;
  imageCount(): number;
  solve(options: RadiometryOptionsData): RadiometrySolution;
  estimateExposure(pose: number[], intrinsics: number[], rgb: Uint8Array, width: number, height: number, group: number): ExposureEstimateData;
  /** Takes another store's solve (same images, e.g. the worker's) and its options as the current one, without solving. */
  adopt(solution: RadiometrySolution, options: RadiometryOptionsData): void;
  delete(): void;
}

export interface BracketCalibrationData {
  ok: boolean;
  message: string;
  inverse: ResponseTableData;
  model: ResponseModelData;
  fitRmsLog: number[];
  normalisedByClipping: boolean;
  /** Per image, the AlignMTB shift [dx, dy] to the middle frame. */
  shifts: Array<[number, number]>;
}

export interface LumicapCoreModule {
  responseModelSrgb(): ResponseModelData;
  responseModelFromTable(table: ResponseTableData): { ok: boolean; message: string; model: ResponseModelData; rmsLog: number[] };
  /** The model's f^-1 table, or why the model is invalid. */
  responseInverseTable(model: ResponseModelData): ResponseTableData | string;
  /**
   * images: RGB8 or RGBA8 (channels 3 or 4), rows top-down; seconds: their exposure times;
   * debevecWeights: 'paper' (zero at codes 0 and 255, the default) or 'opencv' (OpenCV's
   * CalibrateDebevec, the thesis's call).
   */
  calibrateFromBracket(images: Uint8Array[], width: number, height: number, channels: number, seconds: number[], debevecWeights: 'paper' | 'opencv'): BracketCalibrationData;
  RadiometryStore: new () => RadiometryStoreHandle;
  /** Calls of the entry points that run OpenCV (opencv_entries.h) in this instance of the core so far. */
  openCvEntryCount(): number;
}
