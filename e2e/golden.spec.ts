// Golden images: Lantern and WaterBottle rendered under a fixed probe made from a
// panorama (lebombo), from a fixed camera, against committed references
// (e2e/golden/*.rgba.gz, raw RGBA). The metric ignores the background (model-viewer's
// habit): RMS error over object pixels, in dB of full scale: 20 log10(rms / 255).
// Regenerate the references: LUMICAP_UPDATE_GOLDEN=1 npx playwright test e2e/golden.spec.ts
import fs from 'node:fs';
import path from 'node:path';
import { gunzipSync, gzipSync } from 'node:zlib';
import { type Page, expect, test } from '@playwright/test';
import { objectRmsDb } from '../web/src/lab/imageMetrics';
import { openLab } from './helpers/lab';

const SIZE = 256;
const golden = path.resolve(import.meta.dirname, 'golden');

async function render(page: Page, url: string, environment: 'lebombo' | 'warm'): Promise<Uint8Array> {
  const b64 = await page.evaluate(
    async ({ url, size, environment }) => {
      const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
      const pano =
        environment === 'lebombo'
          ? lab.decodeHdr(new Uint8Array(await (await fetch('data/hdri/lebombo_1k.hdr')).arrayBuffer()))
          : { width: 8, height: 4, rgba: new Float32Array(Array.from({ length: 32 }, () => [0.72, 0.36, 0.18, 1]).flat()) };
      // Standing at the origin, 0.35 m tall, as the app places it (modelRenders.ts).
      const { rgba: px } = await (await lab.loadModelRenders()).renderWithLumicap(gl, gpu, core, url, pano, { size, exposureSeconds: 0.25 });
      let str = '';
      for (let i = 0; i < px.length; i += 0x8000) str += String.fromCharCode(...px.subarray(i, i + 0x8000));
      return btoa(str);
    },
    { url, size: SIZE, environment },
  );
  return new Uint8Array(Buffer.from(b64, 'base64'));
}

for (const scene of [
  { name: 'lantern', url: 'data/models/Lantern/glTF/Lantern.gltf' },
  { name: 'waterbottle', url: 'data/models/KhronosSampleModels/SpecGlossVsMetalRough/glTF/SpecGlossVsMetalRough.gltf' },
]) {
  test(`golden image: ${scene.name} under a probe made from lebombo`, async ({ page }) => {
    await openLab(page);
    const got = await render(page, scene.url, 'lebombo');
    const file = path.join(golden, `${scene.name}.rgba.gz`);
    if (process.env['LUMICAP_UPDATE_GOLDEN'] === '1') fs.writeFileSync(file, gzipSync(got, { level: 9 }));
    const reference = new Uint8Array(gunzipSync(fs.readFileSync(file)));
    const same = objectRmsDb(got, reference);
    console.log(`${scene.name}: ${same.pixels} object pixels, RMS ${same.db.toFixed(1)} dB against the reference`);
    expect(same.pixels).toBeGreaterThan(3000);
    // -30 dB (3% of full scale RMS): room for another GPU's filtering and rounding; a
    // change of lighting or material moves object pixels far more (checked next).
    expect(same.db).toBeLessThan(-30);
    // The check can fail: the same object in a uniform warm room fails the bound above.
    const warm = objectRmsDb(await render(page, scene.url, 'warm'), reference);
    console.log(`${scene.name}: under a uniform warm room instead, ${warm.db.toFixed(1)} dB`);
    expect(warm.db).toBeGreaterThan(-30);
  });
}
