// The eval's methods, by name (no GPU code here: the Node-side report reads them too).
export const METHODS = [
  'static', 'ambient', 'oracle-16-srgb8',
  // The metadata camera: exposure times and the response told (no phone browser gives them: an upper bound).
  'sdr-thesis', 'hdr-thesis', 'hdr-lumicap',
  // The phone camera: the same frames with pixels and poses only, as WebXR gives them (auto-exposure scenes).
  'sdr-thesis-phone', 'hdr-t1-phone', 'hdr-lumicap-phone-srgb-prior', 'hdr-lumicap-phone',
] as const;
export type MethodName = (typeof METHODS)[number];

/**
 * The phone engines: the thesis's SDR baseline and lumicap's HDR taking t = 1 and sRGB
 * (what live capture did before), lumicap's HDR with exposures and response from the
 * pixels with the sRGB prior (no calibration), and with the prior a bracket calibration
 * gives (the thesis's method, once per device before AR).
 */
export const PHONE_METHODS = ['sdr-thesis-phone', 'hdr-t1-phone', 'hdr-lumicap-phone-srgb-prior', 'hdr-lumicap-phone'] as const;
export type CapturedMethod = 'sdr-thesis' | 'hdr-thesis' | 'hdr-lumicap' | (typeof PHONE_METHODS)[number];
