// The eval's methods, by name (no GPU code here: the Node-side report reads them too).
export const METHODS = [
  'static', 'ambient', 'oracle-16-srgb8',
  // The metadata camera: exposure times and the response told (no phone browser gives them: an upper bound).
  'sdr-thesis', 'hdr-thesis', 'hdr-lumicap',
  // lumicap's HDR without the clipped-source estimate (capture/clippedSources.ts 'off'): the clip level stays.
  'hdr-lumicap-sources-off',
  // The phone camera: the same frames with pixels and poses only, as WebXR gives them (auto-exposure scenes).
  'sdr-thesis-phone', 'hdr-t1-phone', 'hdr-lumicap-phone-srgb-prior', 'hdr-lumicap-phone',
  // The phone engine without the drift correction (the tracker's poses as they come), and
  // fed the true poses (what a tracker without drift would give): the correction's effect
  // and its ceiling (capture/driftCorrection.ts).
  'hdr-lumicap-phone-drift-off', 'hdr-lumicap-phone-clean-poses',
  // Fill rows: the same engine's probe re-extracted from its kept images with each hole
  // fill (capture/holeFill.ts), without the probe's previous map: flat ambient (the
  // thesis, 4.5.3), pull-push over the up/down prior, other probes' maps + pull-push.
  'hdr-lumicap/fill-ambient', 'hdr-lumicap/fill-pull-push', 'hdr-lumicap/fill-shared',
  'hdr-lumicap-phone/fill-ambient', 'hdr-lumicap-phone/fill-pull-push', 'hdr-lumicap-phone/fill-shared',
] as const;
export type MethodName = (typeof METHODS)[number];

/**
 * The phone engines: the thesis's SDR baseline and lumicap's HDR taking t = 1 and sRGB
 * (what live capture did before), lumicap's HDR with exposures and response from the
 * pixels with the sRGB prior (no calibration), and with the prior a bracket calibration
 * gives (the thesis's method, once per device before AR).
 */
export const PHONE_METHODS = ['sdr-thesis-phone', 'hdr-t1-phone', 'hdr-lumicap-phone-srgb-prior', 'hdr-lumicap-phone', 'hdr-lumicap-phone-drift-off', 'hdr-lumicap-phone-clean-poses'] as const;
export type CapturedMethod = 'sdr-thesis' | 'hdr-thesis' | 'hdr-lumicap' | 'hdr-lumicap-sources-off' | (typeof PHONE_METHODS)[number];

/** The engines with fill rows, and the fills (capture/holeFill.ts FillMethod). */
export const FILL_ROW_ENGINES = ['hdr-lumicap', 'hdr-lumicap-phone'] as const;
export const FILL_ROWS = ['ambient', 'pull-push', 'shared'] as const;
