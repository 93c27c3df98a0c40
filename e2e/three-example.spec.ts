// The library from a user's page (web/examples/three.html): lumicap captures the bundled
// demo session and its three.js adapter lights MeshStandardMaterial spheres; lumicap's own
// shading of the same probe, spheres and exposure is the reference. And each export of
// the probe read back by three.js's own loaders (HDRLoader, EXRLoader, KTX2Loader)
// against the probe's maps read from the GPU.
import { type Page, expect, test } from '@playwright/test';
import { halfToFloat, floatToHalf } from '../web/src/common/half';
import { objectPixelAgreement } from '../web/src/examples/agreement';
import { cubeToEquirect } from '../web/src/export/equirect';

test.describe.configure({ timeout: 240000 });

const bytes = (b64: string) => new Uint8Array(Buffer.from(b64, 'base64'));
const floats = (b64: string) => {
  const b = bytes(b64);
  return new Float32Array(b.buffer, b.byteOffset, b.byteLength / 4);
};

async function openExample(page: Page, query = ''): Promise<void> {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`/examples/three.html${query}`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true' || document.body.dataset.error, null, { timeout: 200000 });
  expect(await page.evaluate(() => document.body.dataset.error ?? null)).toBeNull();
  expect(errors).toEqual([]);
}

type Example = {
  renders(): { width: number; height: number; three: string };
  lumicapRender(): Promise<string>;
  snapshot(): { faceSize: number; radiance: string[]; specular: Array<{ size: number; faces: string[] }> };
  readBack(format: string): Promise<{ width: number; height: number; levels: string[] }>;
};

async function agreementOf(page: Page) {
  const r = await page.evaluate(async () => {
    const ex = window.lumicapExample as Example;
    return { ...ex.renders(), lumicap: await ex.lumicapRender() };
  });
  return objectPixelAgreement(bytes(r.three), bytes(r.lumicap));
}

for (const shared of [false, true]) {
  test(`three.js lit by the adapter agrees with lumicap's own render (${shared ? 'shared context' : 'separate contexts'})`, async ({ page }) => {
    await openExample(page, shared ? '?shared=1' : '');
    const a = await agreementOf(page);
    console.log(`three.js vs lumicap (${shared ? 'shared' : 'separate'}): ${a.db.toFixed(2)} dB over ${a.pixels} px, mask mismatch ${a.maskMismatch}`);
    expect(a.pixels).toBeGreaterThan(4 * 128 * 128 * 0.5);
    expect(a.maskMismatch).toBeLessThan(0.01 * a.pixels);
    // Measured -45.1 dB on the demo session (both ways). The renders differ by design: three.js
    // prefilters with PMREM (its own blur chain) where lumicap importance-samples GGX, takes
    // diffuse light from PMREM's roughest lobe where lumicap convolves an irradiance cube,
    // and uses its analytic DFG fit where lumicap has a BRDF table. 5 dB of margin for that;
    // a mirrored panorama (the convention wrong) measured -21.4 dB, a wrong exposure more.
    expect(a.db).toBeLessThan(-40);
  });
}

test("each export reads back through three.js's loaders as the probe's maps", async ({ page }) => {
  await openExample(page);
  const snap = await page.evaluate(() => (window.lumicapExample as Example).snapshot());
  const n = snap.faceSize;
  const radiance = snap.radiance.map(floats);
  const panorama = cubeToEquirect(radiance, n);
  const w = 4 * n;
  const h = 2 * n;

  const hdr = await page.evaluate(() => (window.lumicapExample as Example).readBack('hdr'));
  expect([hdr.width, hdr.height]).toEqual([w, h]);
  const hd = floats(hdr.levels[0]!);
  let worstHdr = 0;
  for (let p = 0; p < w * h; p++) {
    const max = Math.max(panorama[p * 4]!, panorama[p * 4 + 1]!, panorama[p * 4 + 2]!);
    for (let c = 0; c < 3; c++) worstHdr = Math.max(worstHdr, Math.abs((hd[p * 4 + c]! * 255) / 256 - panorama[p * 4 + c]!) / Math.max(max, 1e-30));
  }
  console.log(`hdr: worst error ${worstHdr.toExponential(3)} of the pixel's largest channel`);
  // Half a mantissa step, 2^(e-9), over the largest channel v > 2^(e-1): 2^-8. Where
  // rounding carries the largest channel to 256 (v just under 2^(e-1), so e steps up) v
  // can be as low as 2^(e-1) (1 - 2^-9): the bound is 2^-8 / (1 - 2^-9) (a map of this
  // session hit 2^-8 x 1.0019 there).
  expect(worstHdr).toBeLessThanOrEqual((2 ** -8 / (1 - 2 ** -9)) * (1 + 1e-6));

  const exr = await page.evaluate(() => (window.lumicapExample as Example).readBack('exr'));
  expect([exr.width, exr.height]).toEqual([w, h]);
  const ed = floats(exr.levels[0]!);
  let worstExr = 0;
  for (let j = 0; j < h; j++)
    for (let k = 0; k < w * 4; k++) {
      const want = halfToFloat(floatToHalf(panorama[j * w * 4 + k]!));
      worstExr = Math.max(worstExr, Math.abs(ed[(h - 1 - j) * w * 4 + k]! - want));
    }
  console.log(`exr: worst difference from the half-rounded panorama ${worstExr}`);
  expect(worstExr).toBe(0); // RGBA with coverage in alpha, each value the nearest half

  const ktx = await page.evaluate(() => (window.lumicapExample as Example).readBack('ktx2'));
  expect([ktx.width, ktx.height]).toEqual([n, n]);
  // Level 0: the radiance cube (coverage in alpha); level l >= 1: the specular mip of that size.
  const expected: Float32Array[][] = [radiance];
  for (let l = 1; snap.specular.some((m) => m.size === n >> l); l++) expected.push(snap.specular.find((m) => m.size === n >> l)!.faces.map(floats));
  expect(ktx.levels.length).toBe(expected.length);
  expect(ktx.levels.length).toBeGreaterThanOrEqual(5);
  ktx.levels.forEach((b64, l) => {
    const got = floats(b64);
    const faces = expected[l]!;
    const texels = faces[0]!.length;
    expect(got.length).toBe(6 * texels);
    let diff = 0;
    faces.forEach((face, f) => {
      for (let k = 0; k < texels; k++) diff = Math.max(diff, Math.abs(got[f * texels + k]! - face[k]!));
    });
    expect(diff, `KTX2 level ${l}: the RGBA16F texels bit for bit`).toBe(0);
  });
});
