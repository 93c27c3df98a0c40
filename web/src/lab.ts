// The building blocks behind the app, exposed on window.lumicap.lab for the evaluation
// and benchmark scripts and the end-to-end tests, which run them in headless Chromium
// on data they control (constant frames, ground-truth cubes). Not used by the app itself.
export { CaptureEngine, DEFAULT_CAPTURE } from './capture/captureEngine';
export { EquirectToCubePass } from './gpu/passes/equirectToCube';
export { createCubeTarget, createFaceArray, disposeTarget, readCubeLevel, readFace } from './gpu/targets';
export { CubePreviewPass } from './render/cubePreview';
export { decodeHdr } from './sources/synthetic/panorama';
export { inverseResponseTable, responseEncode } from './sources/synthetic/cameraResponse';
export { SyntheticCameraPass } from './gpu/passes/syntheticCamera';
export { planSession, intrinsicsOf, DEFAULT_SYNTHETIC } from './sources/synthetic/plan';
export { BrdfLutPass, GgxPrefilterPass, IrradianceCubePass, ShProjectPass, levelRoughness } from './gpu/passes/iblPasses';
export { Program } from './gpu/program';
export { FullscreenTriangle } from './gpu/fullscreen';
export { ObjectRenderer } from './render/objectRenderer';
export { IblProcessor } from './ibl/iblProcessor';
export { createForwardResponseTexture } from './capture/inverseResponseTexture';
export { clipFromCamera, cameraFromWorld, multiply, scaleTranslate } from './render/cameraMatrices';
export { SceneLighting } from './render/sceneLighting';
export { sphereScene } from './render/sphereScene';
export { METHODS, runEvalScene } from './eval/evalScene';
export { objectRmsDb } from './eval/imageMetrics';
/** The prefilter benchmark (three.js PMREM side by side), a separate chunk loaded on demand. */
export const loadPrefilterBench = () => import('./eval/prefilterBench');
export { floatsToBase64, timeRebuild } from './eval/benchPage';
export { CameraReadback, LiveRecorder } from './live/liveRecorder';
export { intrinsicsFromProjection } from './live/cameraIntrinsics';
/** A recorded session held in memory as a replay source (tests). */
export async function replaySourceFromBytes(bytes: Uint8Array) {
  const { ReplaySource } = await import('./sources/replaySource');
  const { decodeWithBrowser } = await import('./sources/browserImageCodec');
  return ReplaySource.fromFile(new Blob([bytes as BlobPart], { type: 'application/zip' }), decodeWithBrowser);
}
export const loadLiveRecording = () => import('./live/liveRecorder');
export { ShToCubePass } from './gpu/passes/shToCube';
