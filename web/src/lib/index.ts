// lumicap's library entry (npm run build:lib -> build/lib/lumicap.js): capture, probe
// lighting, exports. The three.js adapter is its own entry (lumicap/three), so a page
// without three.js does not load it.
export { Lumicap, type LightingEvent, type LumicapEvents, type LumicapOptions } from './lumicap';
export type { CaptureOptions, ExportFormat, Frame, FrameSource, PreviewMaterial, ProbeSnapshot, SourceCapabilities, SourceInfo } from './lumicap';
export { PREVIEW_CAMERA, previewSphereCentre } from './lumicap';
export { EXPORT_FORMATS, probeFiles, sessionZip, sidecarOf, type ExportedFile, type ProbeSidecar } from '../export/probeExport';
export { cubeToEquirect } from '../export/equirect';
