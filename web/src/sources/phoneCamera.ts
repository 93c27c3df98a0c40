// A recorded or synthetic session as a phone's WebXR camera gives it (?camera=phone): the
// same images and poses without exposure times and without the camera's response, so a
// replay runs the capture's phone path (exposures and response from the pixels,
// pixelRadiometry.ts) and the bench can time it. The source's calibration bracket, if it
// has one, stays: a phone calibrates once with a bracket of its own.
import type { Frame, SourceCapabilities } from './frame';
import type { FrameSource } from './frameSource';

const PHONE: SourceCapabilities = { canSetExposure: false, knowsResponse: false };

export function asPhoneCamera(source: FrameSource): FrameSource {
  const bracket = source.calibrationBracket?.bind(source);
  return {
    kind: source.kind,
    label: `${source.label} (as a phone's camera: no exposure times, no response)`,
    capabilities: PHONE,
    cameraResponse: null,
    groundTruthPanorama: source.groundTruthPanorama,
    frameCount: source.frameCount,
    largestImageSide: source.largestImageSide,
    timestampOf: (index) => source.timestampOf(index),
    frame: async (index): Promise<Frame> => ({ ...(await source.frame(index)), exposure: { seconds: 0, iso: 0, source: 'unknown' } }),
    ...(bracket ? { calibrationBracket: bracket } : {}),
    ...(source.restoreGpu ? { restoreGpu: source.restoreGpu.bind(source) } : {}),
    dispose: () => source.dispose(),
  };
}
