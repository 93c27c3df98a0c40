// Assembles synthetic frames and their session header from a plan, whatever renders
// the pixels (GPU pass in the browser, CPU reference in Node) and encodes them.
import { inverseResponseTables } from '../../common/cameraResponse';
import type { Frame, SourceCapabilities } from '../frame';
import type { CameraResponse } from '../sessionSchema';
import type { SessionHeader } from '../sessionWriter';
import { type PlannedFrame, type SyntheticConfig, intrinsicsOf } from './plan';

export type RgbaRenderer = (frame: PlannedFrame) => Uint8Array;
export type ImageEncoder = (rgba: Uint8Array, width: number, height: number) => Promise<{ bytes: Uint8Array; mimeType: 'image/jpeg' | 'image/png' }>;

/** What the synthetic source offers the capture: the metadata camera everything, the phone-like one nothing. */
export function syntheticCapabilities(config: SyntheticConfig): SourceCapabilities {
  return config.cameraMetadata === 'full' ? { canSetExposure: true, knowsResponse: true } : { canSetExposure: false, knowsResponse: false };
}

/** The response the session tells (exact f^-1 tables), or null for the phone-like camera. */
export function syntheticCameraResponse(config: SyntheticConfig): CameraResponse | null {
  return config.cameraMetadata === 'full' ? { kind: 'table', inverse: inverseResponseTables(config.response) } : null;
}

export function syntheticHeader(config: SyntheticConfig, panoramaSha256: string, createdBy: string): SessionHeader {
  const full = config.cameraMetadata === 'full';
  return {
    createdBy,
    device: {
      description: `synthetic ${full ? '' : 'phone-like (no exposure or response metadata) '}camera ${config.width}x${config.height}, ${config.hfovDegrees} deg HFOV, ${config.response} response, ${config.exposure} exposure, seed ${config.seed}, panorama ${config.panoramaName}`,
      capabilities: { canSetExposure: full && config.exposure === 'bracketed', knowsResponse: full },
    },
    intrinsics: intrinsicsOf(config),
    cameraResponse: syntheticCameraResponse(config),
    groundTruth: { panorama: { name: config.panoramaName, sha256: panoramaSha256 }, radianceScale: config.radianceScale, response: config.response },
  };
}

export async function syntheticFrame(config: SyntheticConfig, planned: PlannedFrame, render: RgbaRenderer, encode: ImageEncoder): Promise<Frame> {
  const rgba = render(planned);
  const encoded = await encode(rgba, config.width, config.height);
  return {
    index: planned.index,
    timestampSeconds: planned.timestampSeconds,
    worldFromCamera: planned.reportedPose,
    intrinsics: intrinsicsOf(config),
    exposure: planned.exposureSource === 'unknown' ? { seconds: 0, iso: 0, source: 'unknown' } : { seconds: planned.exposureSeconds, iso: planned.iso, source: planned.exposureSource },
    image: { width: config.width, height: config.height, pixels: rgba.slice(), encoded },
    groundTruth: { worldFromCamera: planned.truePose, exposureSeconds: planned.exposureSeconds },
  };
}
