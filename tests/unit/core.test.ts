// The wasm core under Node: its declared API exists, and ECC alignment through
// embind recovers a known warp from JavaScript-made images.
import { describe, expect, it } from 'vitest';
import { CORE_API_NAMES } from '../../web/src/core/coreModule';
import { knownHomography, makeTexture, renderWarped, runEccSelfCheck } from '../../web/src/core/selfCheck';
import { IDENTITY3, maxCornerDistance } from '../../web/src/core/warp';
import { loadNodeCore } from './nodeCore';

describe('wasm core API', () => {
  it('has every function the TypeScript declaration names', async () => {
    const { module } = await loadNodeCore();
    for (const name of CORE_API_NAMES) expect(typeof (module as unknown as Record<string, unknown>)[name]).toBe('function');
  });

  it('reports the OpenCV it was linked with and a wasm32 target', async () => {
    const info = (await loadNodeCore()).module.buildInfo();
    expect(info.opencvVersion).toBe('4.6.0');
    expect(info.target).toBe('wasm32');
  });
});

describe('ECC alignment through embind', () => {
  it('recovers a known sub-pixel homography within 0.05 px at the corners', async () => {
    const { module } = await loadNodeCore();
    for (const seed of [7, 21, 99]) {
      const r = runEccSelfCheck(module, 128, seed);
      expect(r.ok, r.error).toBe(true);
      // Acceptance bound; exact analytic images leave only the aligner's own error.
      expect(r.cornerErrorPx).toBeLessThan(0.05);
    }
  });

  it('recovers an affine warp with the affine model', async () => {
    const { module } = await loadNodeCore();
    const truth = [0.995, 0.02, -0.8, -0.015, 1.005, 1.1, 0, 0, 1];
    const waves = makeTexture(11);
    const r = module.alignEcc(renderWarped(waves, IDENTITY3, 96, 96), renderWarped(waves, truth, 96, 96), 96, 96, module.enumValues().MotionModel.Affine, 200, 1e-7);
    expect(r.ok, r.error).toBe(true);
    expect(maxCornerDistance(r.warp, truth, 96, 96)).toBeLessThan(0.05);
    expect(r.warp.slice(6)).toEqual([0, 0, 1]);
  });

  it('rejects bad input with a specific message instead of throwing', async () => {
    const { module } = await loadNodeCore();
    const img = renderWarped(makeTexture(1), IDENTITY3, 32, 32);
    expect(module.alignEcc(img, img.subarray(0, 100), 32, 32, module.enumValues().MotionModel.Homography, 50, 1e-6).error).toBe('pixel arrays must hold width*height values');
    const nan = img.slice();
    nan[5] = Number.NaN;
    expect(module.alignEcc(img, nan, 32, 32, module.enumValues().MotionModel.Homography, 50, 1e-6).error).toBe('input image has a non-finite pixel');
    const flat = new Float32Array(32 * 32).fill(0.5);
    const r = module.alignEcc(flat, flat, 32, 32, module.enumValues().MotionModel.Homography, 50, 1e-6);
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/^ECC did not converge/);
  });

  it('starts far from the truth, so the alignment test can fail', () => {
    expect(maxCornerDistance(IDENTITY3, knownHomography(), 128, 128)).toBeGreaterThan(1);
  });
});
