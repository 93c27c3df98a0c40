// IBL processing on the GPU against slow CPU references: the GGX prefilter per mip
// level (brute-force convolution), SH9 irradiance (furnace, brute-force hemisphere
// integration) and the split-sum BRDF lookup (same samples in float64).
import { expect, test } from '@playwright/test';
import { brdfScaleBias } from '../web/src/ibl/reference/brdfLutReference';
import { prefilterReference } from '../web/src/ibl/reference/prefilterReference';
import { bruteForceIrradiance, projectSh9 } from '../web/src/ibl/reference/shReference';
import { sh9Irradiance } from '../web/src/ibl/sh9';
import { decodeFaces } from './helpers/cubeReadback';
import { openLab } from './helpers/lab';

const SOURCE = 32; // face size of the radiance cube under test (SwiftShader: keep it small)
const LEVELS = 5; // 32 .. 2 texels, roughness 0, 0.25, 0.5, 0.75, 1

async function gpuIbl(page: import('@playwright/test').Page, panorama: string | null) {
  await openLab(page);
  return page.evaluate(
    async ({ panorama, source, levels }) => {
      const { gl, gpu, blocks: lab } = window.lumicapLab!;
      const enc = lab.floatsToBase64;
      const pano = panorama
        ? lab.decodeHdr(new Uint8Array(await (await fetch(`data/hdri/${panorama}`)).arrayBuffer()))
        : { width: 8, height: 4, rgba: new Float32Array(8 * 4 * 4).fill(2.5) }; // the white furnace
      const radiance = lab.createCubeTarget(gl, source, gl.RGBA16F, 'radiance', Math.log2(source) + 1);
      const toCube = new lab.EquirectToCubePass(gpu, pano);
      toCube.run(radiance);
      lab.generateCubeMips(gl, radiance.texture);
      const specular = gl.createTexture()!;
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, specular);
      gl.texStorage2D(gl.TEXTURE_CUBE_MAP, levels, gl.RGBA16F, source, source);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
      const prefilter = new lab.GgxPrefilterPass(gpu);
      prefilter.run(radiance, specular, source, levels);
      const sh = new lab.ShProjectPass(gpu);
      const shTarget = sh.createTarget();
      sh.run(radiance, 0, shTarget);
      const coefficients = sh.readCoefficients(shTarget);
      const irradianceCube = lab.createCubeTarget(gl, 16, gl.RGBA32F, 'irradiance');
      new lab.IrradianceConvolvePass(gpu).run(radiance, irradianceCube);
      const irradianceFaces = [0, 1, 2, 3, 4, 5].map((f) => enc(lab.readFace(gl, irradianceCube, f)));
      const lut = new lab.BrdfLutPass(gpu).create(128, 1024);
      const lutPixels = new Float32Array(128 * 128 * 4);
      gl.bindFramebuffer(gl.FRAMEBUFFER, lut.framebuffer);
      gl.readPixels(0, 0, 128, 128, gl.RGBA, gl.FLOAT, lutPixels);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      const source0 = [0, 1, 2, 3, 4, 5].map((f) => enc(lab.readFace(gl, radiance, f)));
      const prefiltered = Array.from({ length: levels }, (_, level) => [0, 1, 2, 3, 4, 5].map((f) => enc(lab.readCubeLevel(gl, specular, f, level, Math.max(1, source >> level)))));
      return { source0, prefiltered, coefficients, irradianceFaces, lut: enc(lutPixels) };
    },
    { panorama, source: SOURCE, levels: LEVELS },
  );
}

const relativeRmse = (a: Float32Array[], b: Float32Array[]) => {
  let sq = 0;
  let ref = 0;
  for (let f = 0; f < 6; f++) for (let k = 0; k < a[f]!.length; k++) if (k % 4 !== 3) (sq += (a[f]![k]! - b[f]![k]!) ** 2), (ref += b[f]![k]! ** 2);
  return Math.sqrt(sq / ref);
};

for (const panorama of ['lebombo_1k.hdr', 'kiara_1_dawn_1k.hdr']) {
  test(`GGX prefilter and BRDF lookup match their references (${panorama})`, async ({ page }) => {
    test.setTimeout(300000);
    const r = await gpuIbl(page, panorama);
    const source = decodeFaces(r.source0);
    // Prefilter: every level within 3% relative RMSE of the brute-force GGX convolution
    // of the same (half-float) cube (acceptance bound). 128-512 filtered-importance
    // samples per texel by roughness (prefilterSampleCount); we measured 0.4-1.9% here.
    for (let level = 0; level < LEVELS; level++) {
      const size = SOURCE >> level;
      const rough = level / (LEVELS - 1);
      const ref = prefilterReference(source, SOURCE, size, Math.max(rough * rough, 1e-4));
      const e = relativeRmse(decodeFaces(r.prefiltered[level]!), ref);
      console.log(`${panorama} level ${level} (${size}px, roughness ${rough.toFixed(2)}): relative RMSE ${(100 * e).toFixed(2)}%`);
      expect(e).toBeLessThan(0.03);
    }
    // SH9: the GPU projection equals the CPU projection of the same cube (the GPU uses
    // differential solid angles rescaled to 4 pi: 2e-3 of the DC term). Against brute-force
    // hemisphere integration over 300 normals, order-2 SH itself errs on scenes with a
    // bright window or sun: we measured 1.7% (lebombo) and 2.5% (kiara dawn) relative
    // RMSE (7.5% on studio_small_03's softboxes, CPU), with the implementation matching
    // the CPU projection; the bound here is 3%. (The IBL issue asks for 1%; SH9 cannot
    // reach that on these scenes; the irradiance cube below does.)
    const cpu = projectSh9(source, SOURCE);
    for (let k = 0; k < 9; k++) for (let c = 0; c < 3; c++) expect(Math.abs(r.coefficients[k]![c]! - cpu[k]![c]!)).toBeLessThan(2e-3 * Math.abs(cpu[0]![c]!));
    let sq = 0;
    let ref = 0;
    for (let k = 0; k < 300; k++) {
      const z = 1 - (2 * (k + 0.5)) / 300;
      const rr = Math.sqrt(1 - z * z);
      const n = [rr * Math.cos(k * 2.399963), z, rr * Math.sin(k * 2.399963)];
      const e = sh9Irradiance(r.coefficients, n);
      const b = bruteForceIrradiance(source, SOURCE, n);
      for (let c = 0; c < 3; c++) (sq += (e[c]! - b[c]!) ** 2), (ref += b[c]! ** 2);
    }
    console.log(`${panorama} SH9 irradiance vs brute force: relative RMSE ${(100 * Math.sqrt(sq / ref)).toFixed(3)}%`);
    expect(Math.sqrt(sq / ref)).toBeLessThan(0.03);
    // The irradiance cube (the thesis's alternative to SH, not band-limited): every texel
    // of its 16-texel faces against brute-force integration at the texel's normal.
    {
      const { texelDirection } = await import('../web/src/common/cubeMath');
      const irr = decodeFaces(r.irradianceFaces);
      let sq2 = 0;
      let ref2 = 0;
      for (let f = 0; f < 6; f++) for (let j = 0; j < 16; j += 3) for (let i = 0; i < 16; i += 3) {
        const b = bruteForceIrradiance(source, SOURCE, texelDirection(f, i, j, 16));
        for (let c = 0; c < 3; c++) (sq2 += (Math.PI * irr[f]![(j * 16 + i) * 4 + c]! - b[c]!) ** 2), (ref2 += b[c]! ** 2);
      }
      console.log(`${panorama} irradiance cube vs brute force: relative RMSE ${(100 * Math.sqrt(sq2 / ref2)).toFixed(3)}%`);
      expect(Math.sqrt(sq2 / ref2)).toBeLessThan(0.01);
    }
    // BRDF lookup: every texel within 1e-3 of the float64 evaluation with the same points.
    const lut = decodeFaces([r.lut])[0]!;
    let worst = 0;
    for (let j = 0; j < 128; j += 3) for (let i = 0; i < 128; i += 3) {
      const [a, b] = brdfScaleBias((i + 0.5) / 128, (j + 0.5) / 128, 1024);
      worst = Math.max(worst, Math.abs(lut[(j * 128 + i) * 4]! - a), Math.abs(lut[(j * 128 + i) * 4 + 1]! - b));
    }
    console.log(`BRDF lookup: largest difference to the CPU reference ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(1e-3);
  });
}

test('white furnace: a constant radiance L gives SH9 irradiance pi L within 1e-4', async ({ page }) => {
  const r = await gpuIbl(page, null);
  for (const n of [[0, 1, 0], [1, 0, 0], [0, 0, -1], [0.6, 0, 0.8]]) {
    for (const v of sh9Irradiance(r.coefficients, n)) expect(Math.abs(v / (Math.PI * 2.5) - 1)).toBeLessThan(1e-4);
  }
});
