// Rendering: the white furnace (a white rough metal sphere in a uniform environment
// must render uniform), and the placed Lantern lit by the captured probe in the demo.
import { expect, test } from '@playwright/test';
import { srgbDecode } from '../web/src/common/cameraResponse';
import { openLab } from './helpers/lab';

test('white furnace: a white metallic sphere in a uniform environment renders uniform', async ({ page }) => {
  await openLab(page);
  const result = await page.evaluate(async () => {
    const { gl, gpu, blocks: lab } = window.lumicapLab!;
    const out: Record<string, number[]> = {};
    const pano = { width: 8, height: 4, rgba: new Float32Array(8 * 4 * 4).fill(1) };
    const cube = lab.createCubeTarget(gl, 32, gl.RGBA16F, 'furnace', 6);
    const toCube = new lab.EquirectToCubePass(gpu, pano);
    toCube.run(cube);
    const ibl = new lab.IblProcessor(gpu);
    const lighting = ibl.process(cube, null);
    const renderer = new lab.ObjectRenderer(gpu);
    const forward = lab.createForwardResponseTexture(gl, { kind: 'named', name: 'srgb' });
    for (const [name, roughness, multi, metallic, cube] of [
      ['rough, energy-compensated', 1, true, 1, false],
      ['medium, energy-compensated', 0.5, true, 1, false],
      ['rough, single scattering', 1, false, 1, false],
      ['white dielectric, diffuse from SH9', 1, true, 0, false],
      ['white dielectric, diffuse from the irradiance cube', 1, true, 0, true],
    ] as const) {
      await renderer.setModel(lab.sphereScene([{ center: [0, 0, 0], radius: 1, baseColor: [1, 1, 1], metallic, roughness }]));
      const size = 128;
      const k = { fx: 200, fy: 200, cx: 64, cy: 64, width: size, height: size };
      const pose = { position: [0, 0, 3] as [number, number, number], orientation: [0, 0, 0, 1] as [number, number, number, number] };
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.viewport(0, 0, size, size);
      gl.clearColor(0, 0, 0, 1);
      gl.clear(gl.COLOR_BUFFER_BIT);
      renderer.draw({
        clipFromWorld: lab.multiply(lab.clipFromCamera(k), lab.cameraFromWorld(pose)), cameraPosition: pose.position,
        worldFromObject: lab.scaleTranslate(1, [0, 0, 0]), a: { lighting, scale: 1 }, b: { lighting, scale: 1 }, mixB: 0,
        brdfLut: ibl.brdfLut, forwardResponse: forward, exposureSeconds: 0.5, multiScatter: multi, diffuse: cube ? 'irradiance-cube' : 'sh9',
      });
      const px = new Uint8Array(size * size * 4);
      gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, px);
      // Pixels well inside the sphere's silhouette (radius ~66 px at this distance).
      const values: number[] = [];
      for (let y = 0; y < size; y++) for (let x = 0; x < size; x++) if (Math.hypot(x + 0.5 - 64, y + 0.5 - 64) < 58) values.push(px[(y * size + x) * 4 + 1]!);
      out[name] = values;
    }
    return out;
  });
  for (const [name, codes] of Object.entries(result)) {
    const linear = codes.map((c) => srgbDecode(c / 255));
    const mean = linear.reduce((a, b) => a + b, 0) / linear.length;
    const spread = (Math.max(...linear) - Math.min(...linear)) / mean;
    console.log(`furnace ${name}: mean ${(mean / 0.5).toFixed(4)} of the environment, spread ${(100 * spread).toFixed(2)}%`);
    result[name] = [mean / 0.5, spread];
  }
  // Energy-compensated: the sphere is the environment's radiance everywhere. Tolerance
  // 3%: a half-float environment, the 128^2 LUT's bilinear lookup, 8-bit output (0.4%
  // steps at this level) and the SH9 term at grazing angles.
  for (const name of ['rough, energy-compensated', 'medium, energy-compensated', 'white dielectric, diffuse from SH9', 'white dielectric, diffuse from the irradiance cube']) {
    expect(Math.abs(result[name]![0]! - 1), name).toBeLessThan(0.03);
    expect(result[name]![1]!, name).toBeLessThan(0.03);
  }
  // Single scattering (Karis 2013 as is) loses energy on a rough metal: the check can fail.
  expect(result['rough, single scattering']![0]!).toBeLessThan(0.9);
});

test('the demo places the Lantern and lights it from the captured probe, or statically on request', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  // The demo once (the page loops it unless told not to).
  await page.goto('/?speed=max&loop=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.waitForFunction(() => document.body.dataset.playback === 'ended', null, { timeout: 120000 });
  await expect(page.locator('#message')).toBeHidden();
  // After the first build the object is lit by the captured probes nearest to it (the
  // cross-fade takes 1 s of session time, on the app's frame clock: over by the end of
  // the 40 s demo; the AR user's walk around the object makes several probes).
  await page.evaluate(() => window.lumicap!.player.seek(110));
  await expect(page.locator('#lighting-info')).toHaveText(/^probes? \d+( and \d+ by inverse distance)?$/);
  const anchor = await page.evaluate(() => window.lumicap!.state().anchor);
  expect(anchor![1]).toBe(0); // on the floor
  await page.selectOption('#lighting-mode', 'static');
  await page.evaluate(() => window.lumicap!.player.seek(111));
  await expect(page.locator('#lighting-info')).toHaveText('static (chosen)');
  expect(errors).toEqual([]);
});

test('split view: the object under captured light beside the same object under the ground truth', async ({ page }) => {
  await page.goto('/?speed=max&split=1&loop=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.waitForFunction(() => document.body.dataset.playback === 'ended', null, { timeout: 120000 });
  await page.evaluate(() => window.lumicap!.player.seek(110));
  await expect(page.locator('#lighting-info')).toHaveText(/^left: probes? \d+( and \d+ by inverse distance)?; right: ground truth \(st_fagans_interior_1k.hdr\)$/);
});

test('two probes in different light: the object between them blends them by inverse distance', async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(() => {
    const { gpu, core, blocks: lab } = window.lumicapLab!;
    const ibl = new lab.IblProcessor(gpu);
    const engine = new lab.ProbePipeline(gpu, core, ibl, null, { faceSize: 32, scheduler: { minIntervalSeconds: 0, firstBuildReadyCones: 1 } });
    let index = 0;
    const visit = (x: number, rgb: number[]) => {
      const pixels = new Uint8Array(64 * 48 * 4);
      for (let i = 0; i < 64 * 48; i++) pixels.set([rgb[0]!, rgb[1]!, rgb[2]!, 255], i * 4);
      for (const t of [1 / 100, 1 / 50, 1 / 25]) {
        engine.onFrame({ index, timestampSeconds: index * 0.1, worldFromCamera: { position: [x, 1.5, 0], orientation: [0, 0, 0, 1] }, intrinsics: { fx: 40, fy: 40, cx: 32, cy: 24, width: 64, height: 48 }, exposure: { seconds: t, iso: 100, source: 'metadata' }, image: { width: 64, height: 48, pixels } }, { canSetExposure: false, knowsResponse: false });
        index++;
      }
    };
    visit(0, [200, 60, 40]); // a warm room around probe 0
    engine.capture.buildNow(0);
    visit(2, [40, 60, 200]); // a cold one around probe 1, 2 m away
    engine.capture.buildNow(1);
    const lighting = new lab.SceneLighting(gpu, ibl);
    const at = (x: number, t: number) => {
      const c = lighting.choose(engine, [x, 0, 0], 0.01, t);
      return { mixB: c.mixB, description: c.description, a: engine.litProbes().find((p) => engine.lightingOf(p) === c.a.lighting) ?? -1 };
    };
    const out = { fading: at(0.5, 0), quarter: at(0.5, 2), middle: at(1, 3), near1: at(1.8, 4) };
    lighting.dispose();
    engine.dispose();
    ibl.dispose();
    return out;
  });
  expect(r.fading.description).toBe('fading in probe 0'); // first light: static -> captured over 1 s
  expect(r.quarter.description).toBe('probes 0 and 1 by inverse distance');
  expect(r.quarter.mixB).toBeCloseTo(0.25, 6); // d = 0.5 and 1.5 m: weights 2 and 2/3
  expect(r.middle.mixB).toBeCloseTo(0.5, 6);
  expect(r.near1.a).toBe(1); // the nearer probe is set A
  expect(r.near1.mixB).toBeCloseTo(1 / 1.8 / (1 / 0.2 + 1 / 1.8), 6); // d = 0.2 and 1.8 m: 0.1
});
