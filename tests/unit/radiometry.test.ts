// The radiometry in the wasm core under Node: the bracket calibration (AlignMTB +
// CalibrateDebevec) gives the same curve as native OpenCV on the same bracket, and is
// close to the synthetic camera's true curve; the response model's tables agree with
// the bindings' description.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { describe, expect, it } from 'vitest';
import { decodeHdr } from '../../web/src/common/panorama';
import { inverseResponseTables } from '../../web/src/common/cameraResponse';
import { renderFrameCpu } from '../../web/src/sources/synthetic/cpuRenderer';
import { DEFAULT_SYNTHETIC, intrinsicsOf, planCalibrationBracket, planSession } from '../../web/src/sources/synthetic/plan';
import { proceduralTrajectory } from '../../web/src/sources/synthetic/trajectory';
import { loadNodeCore } from './nodeCore';

const root = path.resolve(__dirname, '..', '..');
const cache = process.env['LUMICAP_CACHE'] || path.join(os.homedir(), '.cache', 'lumicap');

/** A synthetic camera's calibration bracket, rendered on the CPU: 160x120, S-curve, noise. */
function bracket() {
  const pano = decodeHdr(new Uint8Array(fs.readFileSync(path.join(cache, 'assets', 'hdri', 'lebombo_1k.hdr'))));
  const config = { ...DEFAULT_SYNTHETIC, width: 160, height: 120, response: 'lumicap-s-curve' as const, durationSeconds: 0.1 };
  const first = planSession(config, proceduralTrajectory(config.seed, 1, { walk: false }), pano)[0]!;
  const planned = planCalibrationBracket(config, first, pano);
  const options = { intrinsics: intrinsicsOf(config), response: config.response, radianceScale: config.radianceScale, noise: true, seed: 5 };
  return { images: planned.map((p) => renderFrameCpu(pano, p, options)), seconds: planned.map((p) => p.exposureSeconds), width: config.width, height: config.height };
}

describe('bracket calibration', () => {
  // Both Debevec solves: the paper's weights (the default) and OpenCV's CalibrateDebevec (the thesis's call).
  for (const weights of ['paper', 'opencv'] as const) {
    it(`wasm equals native OpenCV on the same bracket, within 1% per code over 16..240 (Debevec weights: ${weights})`, async () => {
      const { module } = await loadNodeCore();
      const b = bracket();
      const wasm = module.calibrateFromBracket(b.images, b.width, b.height, 4, b.seconds, weights);
      expect(wasm.ok, wasm.message).toBe(true);
      const file = path.join(os.tmpdir(), `lumicap-bracket-${process.pid}.rgba`);
      fs.writeFileSync(file, Buffer.concat(b.images.map((i) => Buffer.from(i))));
      const args = [...(weights === 'opencv' ? ['--opencv'] : []), file, String(b.width), String(b.height), ...b.seconds.map(String)];
      const native = JSON.parse(execFileSync(path.join(root, 'build', 'native', 'lumicap_calibrate_bracket'), args, { encoding: 'utf8' })) as { ok: boolean; message: string; inverse: number[][]; shifts: number[][] };
      fs.rmSync(file);
      expect(native.ok, native.message).toBe(true);
      expect(wasm.shifts).toEqual(native.shifts);
      let worst = 0;
      (['r', 'g', 'b'] as const).forEach((c, k) => {
        for (let code = 16; code <= 240; code++) worst = Math.max(worst, Math.abs(wasm.inverse[c][code]! / native.inverse[k]![code]! - 1));
      });
      // Close to the truth too: the check can fail (a linear camera is 0.24 off this curve).
      const truth = inverseResponseTables('lumicap-s-curve');
      let sq = 0;
      for (let code = 16; code <= 240; code++) sq += (Math.log(wasm.inverse.g[code]!) - Math.log(truth.g[code]!)) ** 2;
      const rmse = Math.sqrt(sq / 225);
      console.log(`bracket calibration (${weights}), wasm vs native: worst relative difference ${worst.toExponential(2)} over codes 16..240, shifts ${JSON.stringify(native.shifts)}; against the true S-curve (G): log RMSE ${rmse.toFixed(4)}`);
      // 1%: the same OpenCV source, built by two compilers (float rounding and the SVD's order of operations may differ).
      expect(worst).toBeLessThan(0.01);
      // 0.08: twice the measured 0.041 on this small 160x120 bracket (few clipped pixels
      // fix the scale); the eval's 640x480 brackets give 0.003..0.033 (the acceptance figure).
      expect(rmse).toBeLessThan(0.08);
    });
  }

  it('refuses a bracket of two exposures with its reason', async () => {
    const { module } = await loadNodeCore();
    const b = bracket();
    const r = module.calibrateFromBracket(b.images.slice(0, 2), b.width, b.height, 4, b.seconds.slice(0, 2), 'paper');
    expect(r.ok).toBe(false);
    expect(r.message).toBe('a bracket needs at least 3 frames (got 2)');
  });

  it('the sRGB model reproduces the sRGB table within its stated fit (0.0064 log RMSE over codes 16..240)', async () => {
    const { module } = await loadNodeCore();
    const table = module.responseInverseTable(module.responseModelSrgb());
    if (typeof table === 'string') throw new Error(table);
    const truth = inverseResponseTables('srgb');
    let sq = 0;
    for (let code = 16; code <= 240; code++) sq += (Math.log(table.g[code]!) - Math.log(truth.g[code]!)) ** 2;
    expect(Math.sqrt(sq / 225)).toBeLessThan(0.008);
    // A model the core refuses comes back as its reason.
    expect(module.responseInverseTable({ terms: 0, a: [[], [], []] })).toMatch(/terms/);
  });
});
