// The simulated phone sensor, shared by the GPU renderer (as uniforms) and the CPU
// reference renderer. Per pixel and channel:
//   x = radiance * exposureSeconds * radianceScale * iso / 100      linear exposure
//   x += sigma * n,  sigma^2 = x * (iso / 100) / FULL_WELL + READ_NOISE^2   shot + read noise
//   y = response(clamp(x, 0, 1))                                    saturation at 1.0
//   code = round(255 y)                                             8-bit quantisation
// n is a standard normal drawn from integer hashes of (seed, frame, pixel, channel),
// so the CPU and the GPU draw the same noise.
export const SENSOR = {
  /** Electrons (arbitrary units) at full scale at ISO 100: shot-noise variance x / FULL_WELL. */
  fullWell: 4000,
  /** Read noise standard deviation, in units of full scale. */
  readNoise: 0.002,
  /** Exposure times a phone's auto-exposure uses. */
  minExposureSeconds: 1 / 8000,
  maxExposureSeconds: 1 / 15,
  /** Auto-exposure aims the metered mean at this linear exposure (18% grey). */
  meteringTarget: 0.18,
  /** Auto-exposure settles with this time constant (log domain). */
  autoExposureLagSeconds: 0.3,
} as const;
