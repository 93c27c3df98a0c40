// A check the app runs at start-up and the tests run in Node and in the browser:
// two analytic textured images related by a known sub-pixel homography go through
// the wasm core's ECC alignment (OpenCV findTransformECC), and the recovered warp is
// compared with the known one at the image corners.
//
// The texture is sampled analytically at every pixel, for the reference and the
// warped image alike, so no interpolation error enters the reference: what is left
// is the aligner's own error. (tests/native/test_pattern.h builds the same kind of
// pair in C++ for the native test.)
import { SplitMix64 } from '../common/rng';
import type { LumicapCoreModule } from './lumicap_core';
import { IDENTITY3, type Mat3, applyWarp, invert3, maxCornerDistance } from './warp';

interface Wave {
  kx: number;
  ky: number;
  phase: number;
  amplitude: number;
}

// Wavelengths of 24..64 px: OpenCV warps bilinearly, and its error grows as
// (pixel / wavelength)^2, which would bias the recovered warp on finer texture.
export function makeTexture(seed: number): Wave[] {
  const rng = new SplitMix64(seed);
  const waves: Wave[] = [];
  for (let i = 0; i < 8; i++) {
    const angle = rng.uniform(0, 2 * Math.PI);
    const k = (2 * Math.PI) / rng.uniform(24, 64);
    waves.push({ kx: k * Math.cos(angle), ky: k * Math.sin(angle), phase: rng.uniform(0, 2 * Math.PI), amplitude: rng.uniform(0.02, 0.06) });
  }
  return waves;
}

/** Renders f(warp^-1 p) at every pixel p. */
export function renderWarped(waves: Wave[], warp: Mat3, width: number, height: number): Float32Array {
  const inv = invert3(warp);
  const out = new Float32Array(width * height);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const [sx, sy] = applyWarp(inv, x, y);
      let v = 0.5;
      for (const w of waves) v += w.amplitude * Math.sin(w.kx * sx + w.ky * sy + w.phase);
      out[y * width + x] = v;
    }
  }
  return out;
}

/** 1.3/0.7 px shift, 1 degree rotation, 1% scale, slight perspective. */
export function knownHomography(): number[] {
  const a = (1 * Math.PI) / 180;
  const s = 1.01;
  return [s * Math.cos(a), -s * Math.sin(a), 1.3, s * Math.sin(a), s * Math.cos(a), 0.7, 2e-5, -1.5e-5, 1];
}

export interface SelfCheckResult {
  ok: boolean;
  cornerErrorPx: number;
  correlation: number;
  milliseconds: number;
  error: string;
}

export function runEccSelfCheck(core: LumicapCoreModule, size = 128, seed = 7): SelfCheckResult {
  const waves = makeTexture(seed);
  const truth = knownHomography();
  const templ = renderWarped(waves, IDENTITY3, size, size);
  const input = renderWarped(waves, truth, size, size);
  const t0 = performance.now();
  const r = core.alignEcc(templ, input, size, size, core.enumValues().MotionModel.Homography, 200, 1e-7);
  const milliseconds = performance.now() - t0;
  return {
    ok: r.ok,
    cornerErrorPx: r.ok ? maxCornerDistance(r.warp, truth, size, size) : Number.POSITIVE_INFINITY,
    correlation: r.correlation,
    milliseconds,
    error: r.error,
  };
}
