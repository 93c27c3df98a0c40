// The synthetic source on the GPU (SwiftShader) against the CPU reference renderer of
// the same panorama, poses and camera, and its determinism.
import { createHash } from 'node:crypto';
import { type Page, expect, test } from '@playwright/test';
import { SessionReader } from '../web/src/sources/sessionReader';
import { renderFrameCpu } from '../web/src/sources/synthetic/cpuRenderer';
import { decodeHdr } from '../web/src/common/panorama';
import { intrinsicsOf, planSession } from '../web/src/sources/synthetic/plan';
import { proceduralTrajectory } from '../web/src/sources/synthetic/trajectory';
import { syntheticConfigFromParams } from '../web/src/sources/synthetic/configFromParams';
import { openLab } from './helpers/lab';

const QUERY = 'synthetic=lebombo_1k.hdr&seed=5&duration=1&width=160&height=120&encoding=png&autoplay=0&exposure=bracketed';

/** Frames of the synthetic session `query` rendered by the GPU source, in a freshly loaded lab page. */
async function gpuFrames(page: Page, query: string, indices: number[]): Promise<Uint8Array[]> {
  await openLab(page);
  const b64 = await page.evaluate(async ({ query, list }) => {
    const { gpu, blocks: lab } = window.lumicapLab!;
    const source = await lab.syntheticSourceFromQuery(gpu, query);
    const out = list.map((i) => {
      const px = source.renderPixels(i);
      let s = '';
      for (let k = 0; k < px.length; k += 0x8000) s += String.fromCharCode(...px.subarray(k, k + 0x8000));
      return btoa(s);
    });
    source.dispose();
    return out;
  }, { query, list: indices });
  return b64.map((s) => new Uint8Array(Buffer.from(s, 'base64')));
}

async function openSynthetic(page: Page, query: string): Promise<void> {
  await page.goto(`/?${query}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await expect(page.locator('#message')).toBeHidden();
  await expect(page.locator('#source-label')).toContainText('synthetic lebombo_1k.hdr');
}

for (const noise of ['0', '1']) {
  test(`GPU frames match the CPU reference renderer (noise ${noise === '1' ? 'on' : 'off'})`, async ({ page }) => {
    const query = `${QUERY}&noise=${noise}`;
    const pano = decodeHdr(new Uint8Array(await (await page.request.get('/data/hdri/lebombo_1k.hdr')).body()));
    const { config } = syntheticConfigFromParams(new URLSearchParams(query));
    const plan = planSession(config, proceduralTrajectory(config.seed, config.durationSeconds), pano);
    const indices = [0, 4, 8];
    const gpu = await gpuFrames(page, query, indices);
    indices.forEach((i, n) => {
      const cpu = renderFrameCpu(pano, plan[i]!, { intrinsics: intrinsicsOf(config), response: config.response, radianceScale: config.radianceScale, noise: config.noise, seed: config.seed });
      let sum = 0;
      let count = 0;
      for (let k = 0; k < cpu.length; k++) if (k % 4 !== 3) (sum += Math.abs(cpu[k]! - gpu[n]![k]!)), count++;
      const mad = sum / count;
      console.log(`frame ${i}: mean absolute difference GPU vs CPU = ${mad.toFixed(4)} / 255`);
      // Acceptance bound 1/255: both sample the panorama bilinearly by hand and draw the
      // same integer-hashed noise; what remains is float rounding (GPU float32 vs JS
      // float64) flipping a few values across an 8-bit rounding boundary.
      expect(mad).toBeLessThan(1);
    });
  });
}

test('the same seed gives byte-identical GPU frames, across page loads', async ({ page }) => {
  const hash = (b: Uint8Array) => createHash('sha256').update(b).digest('hex');
  const first = (await gpuFrames(page, `${QUERY}&noise=1`, [2, 2])).map(hash);
  expect(first[0]).toBe(first[1]);
  expect((await gpuFrames(page, `${QUERY}&noise=1`, [2])).map(hash)[0]).toBe(first[0]);
  expect((await gpuFrames(page, `${QUERY.replace('seed=5', 'seed=6')}&noise=1`, [2])).map(hash)[0]).not.toBe(first[0]);
});

test('a synthetic session saves as a valid session file with ground truth', async ({ page }) => {
  await openSynthetic(page, `${QUERY}&noise=1`);
  const download = page.waitForEvent('download');
  await page.locator('#save-session').click();
  const file = await (await download).path();
  const { readFileSync } = await import('node:fs');
  const reader = SessionReader.fromBytes(new Uint8Array(readFileSync(file)));
  expect(reader.frameCount).toBe(10);
  expect(reader.manifest.groundTruth?.panorama.name).toBe('lebombo_1k.hdr');
  expect(reader.manifest.groundTruth?.poses).toHaveLength(10);
  expect(reader.manifest.cameraResponse?.kind).toBe('table');
  expect(reader.encodedImage(0).mimeType).toBe('image/png');
});

test('a phone session (no exposure, no response) carries its calibration bracket: the capture calibrates from it, saved and replayed alike; a bad bracket says why and capture goes on', async ({ page }) => {
  const { unzipSync, zipSync } = await import('fflate');
  const { readFileSync } = await import('node:fs');
  const phone = 'synthetic=lebombo_1k.hdr&seed=5&duration=1&width=160&height=120&encoding=png&autoplay=0&camera=phone';
  await openSynthetic(page, phone);
  await page.waitForFunction(() => document.body.dataset.calibration === 'session bracket');
  await expect(page.locator('#calibration-info')).toContainText('response calibrated from the session bracket (7 exposures, Debevec and Malik');

  const download = page.waitForEvent('download');
  await page.locator('#save-session').click();
  const bytes = new Uint8Array(readFileSync(await (await download).path()));
  const reader = SessionReader.fromBytes(bytes);
  expect(reader.manifest.cameraResponse).toBeNull();
  expect(reader.manifest.frames.every((f) => f.exposure.source === 'unknown')).toBe(true);
  expect(reader.manifest.calibration?.images.map((c) => c.exposureSeconds)).toHaveLength(7);

  // Replayed: the same calibration from the recorded bracket (its PNGs decoded by the browser).
  await page.goto('/?speed=max&autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.locator('#session-file').setInputFiles({ name: 'phone.zip', mimeType: 'application/zip', buffer: Buffer.from(bytes) });
  await page.waitForFunction(() => document.body.dataset.calibration === 'session bracket');
  await expect(page.locator('#message')).toBeHidden();

  // The same session with all its bracket exposures equal: the specific refusal, the sRGB prior, and the session still plays.
  const files = unzipSync(bytes);
  const manifest = JSON.parse(new TextDecoder().decode(files['manifest.json']!));
  for (const c of manifest.calibration.images) c.exposureSeconds = 0.01;
  files['manifest.json'] = new TextEncoder().encode(JSON.stringify(manifest));
  await page.locator('#session-file').setInputFiles({ name: 'flat-bracket.zip', mimeType: 'application/zip', buffer: Buffer.from(zipSync(files, { level: 0 })) });
  await page.waitForFunction(() => document.body.dataset.calibration === 'none');
  await expect(page.locator('#calibration-info')).toHaveText('the calibration bracket was not used: exposure times are all equal: a bracket needs different exposures; the response prior stays sRGB');
  await page.waitForFunction(() => document.body.dataset.playback === 'ended', null, { timeout: 60000 });
  await expect(page.locator('#message')).toBeHidden();
});
