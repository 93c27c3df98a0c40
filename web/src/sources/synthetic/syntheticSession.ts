// Assembles synthetic frames and their session header from a plan, whatever renders
// the pixels (GPU pass in the browser, CPU reference in Node) and encodes them.
import type { Frame, SourceCapabilities } from '../frame';
import type { SessionHeader } from '../sessionWriter';
import { inverseResponseTable } from './cameraResponse';
import { type PlannedFrame, type SyntheticConfig, intrinsicsOf } from './plan';

export type RgbaRenderer = (frame: PlannedFrame) => Uint8Array;
export type ImageEncoder = (rgba: Uint8Array, width: number, height: number) => Promise<{ bytes: Uint8Array; mimeType: 'image/jpeg' | 'image/png' }>;

export const SYNTHETIC_CAPABILITIES: SourceCapabilities = { canSetExposure: true, knowsResponse: true };

export function syntheticHeader(config: SyntheticConfig, panoramaSha256: string, createdBy: string): SessionHeader {
  const table = inverseResponseTable(config.response);
  return {
    createdBy,
    device: {
      description: `synthetic phone camera ${config.width}x${config.height}, ${config.hfovDegrees} deg HFOV, ${config.response} response, ${config.exposure} exposure, seed ${config.seed}, panorama ${config.panoramaName}`,
      capabilities: { canSetExposure: config.exposure === 'bracketed', knowsResponse: true },
    },
    intrinsics: intrinsicsOf(config),
    cameraResponse: { kind: 'table', inverse: { r: table, g: table, b: table } },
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
    exposure: { seconds: planned.exposureSeconds, iso: planned.iso, source: planned.exposureSource },
    image: { width: config.width, height: config.height, pixels: rgba.slice(), encoded },
    groundTruth: { worldFromCamera: planned.truePose, exposureSeconds: planned.exposureSeconds },
  };
}
