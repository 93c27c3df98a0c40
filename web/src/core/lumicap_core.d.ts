// Hand-written declaration of the embind API in wasm-core/bindings/jsbindings.cpp.
// Keep the two in step: tests/unit/coreApi.test.ts checks that every name declared
// here exists on the loaded module.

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
