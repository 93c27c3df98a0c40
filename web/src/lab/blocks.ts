// The building blocks behind the app, for the evaluation and benchmark scripts and the
// end-to-end tests, which run them in headless Chromium on data they control (constant
// frames, ground-truth cubes, synthetic sessions). lab/main.ts publishes them on
// window.lumicapLab in web/lab.html; the app's bundle does not contain them.
export { CaptureSession } from '../capture/captureSession';
export { ProbeStore } from '../capture/probeStore';
export { DEFAULT_CAPTURE, THESIS_HDR } from '../capture/captureOptions';
export { RadianceExtractor } from '../capture/radianceExtractor';
export { PlatformLightEstimate } from '../capture/platformEstimate';
export { createForwardResponseTexture } from '../capture/inverseResponseTexture';
export { decodeHdr, panoramaMeanRadiance } from '../common/panorama';
export { texelDirection } from '../common/cubeMath';
export { CameraReadback } from '../gpu/cameraReadback';
export { GpuContext } from '../gpu/gpuContext';
export { mirroredState } from '../gpu/glStateMirror';
export { ADDITIVE_BLEND, withPassState } from '../gpu/passState';
export { BrdfLutPass } from '../gpu/passes/brdfLut';
export { CubePreviewPass } from '../gpu/passes/cubePreview';
export { EquirectToCubePass } from '../gpu/passes/equirectToCube';
export { GgxPrefilterPass } from '../gpu/passes/ggxPrefilter';
export { IrradianceConvolvePass } from '../gpu/passes/irradianceConvolve';
export { ShProjectPass } from '../gpu/passes/shProject';
export { ShToCubePass } from '../gpu/passes/shToCube';
export { createCubeTarget, createFaceArray, createRenderbufferTarget, disposeTarget, generateCubeMips, readCubeLevel, readFace, readFaces, uploadCubeFaces } from '../gpu/targets';
export { Program } from '../gpu/program';
export { IblProcessor } from '../ibl/iblProcessor';
export { ProbePipeline } from '../ibl/probePipeline';
export { clipFromCamera, cameraFromWorld, multiply, scaleTranslate } from '../render/cameraMatrices';
export { ObjectRenderer } from '../render/objectRenderer';
export { GroundShadow } from '../render/groundShadow';
export { standingTransform } from '../render/placement';
export { SceneLighting } from '../render/sceneLighting';
export { sphereScene } from '../render/sphereScene';
export { loadGltfAsset } from '../render/gltfAsset';
export { inverseResponseTable, responseEncode } from '../common/cameraResponse';
export { intrinsicsOf, planSession, DEFAULT_SYNTHETIC } from '../sources/synthetic/plan';
export { SyntheticCameraPass } from '../sources/synthetic/syntheticCamera';
export { SyntheticSource } from '../sources/synthetic/syntheticSource';
export { syntheticConfigFromParams } from '../sources/synthetic/configFromParams';
export { intrinsicsFromProjection } from '../sources/live/cameraIntrinsics';
export { LiveRecorder, opfsRecordingFile } from '../sources/live/liveRecorder';
export { runEvalScene } from './evalScene';
export { METHODS } from './evalMethods';
export { objectRmsDb } from './imageMetrics';
export { floatsToBase64, timeRebuild } from './benchPage';
/** The prefilter benchmark (three.js PMREM side by side), a separate chunk loaded on demand. */
export const loadPrefilterBench = () => import('./prefilterBench');
/** lumicap's and three.js's renders of a glTF model (three.js loaded only when asked). */
export const loadModelRenders = () => import('./modelRenders');
export const loadAnimationPoses = () => import('./animationPoses');
/** A recorded session held in memory as a replay source. */
export async function replaySourceFromBytes(bytes: Uint8Array) {
  const { ReplaySource } = await import('../sources/replaySource');
  const { decodeWithBrowser } = await import('../sources/browserImageCodec');
  return ReplaySource.fromFile(new Blob([bytes as BlobPart], { type: 'application/zip' }), decodeWithBrowser);
}
export { captureSource, syntheticSourceFromQuery } from './sessions';
export { releaseFrame } from '../sources/frame';
export { sourceFromUrl } from '../sources/sourceFromUrl';
export { CubeFaceProbePass, SpecularLodProbePass } from './cubeFaceProbe';
export { sampleIrradianceGrid, sampleSpecularGrid } from './gridSample';
export { CoreWorker } from '../core/coreWorker';
export { DriftCorrection, MAX_OWN_SHARE } from '../capture/driftCorrection';
export { quatToRotationVector, rotationVectorToQuat, angleBetweenDegrees } from '../capture/driftFilter';
export { ImageStore } from '../capture/imageStore';
export { createInverseResponseTexture } from '../capture/inverseResponseTexture';
export { quatConjugate, quatFromAxisAngle, quatMultiply } from '../common/quat';
export { CLEAN_POSES, REALISTIC_POSES } from '../sources/synthetic/plan';
