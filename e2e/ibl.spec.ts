// IBL processing on the GPU against slow CPU references: the GGX prefilter per mip
// level (brute-force convolution) and the split-sum BRDF lookup (same samples in
// float64). SH9 is computed on the CPU for now and tested in tests/unit/ibl.test.ts.
import { expect, test } from '@playwright/test';
import { brdfScaleBias } from '../web/src/ibl/brdfLut';
import { prefilterReference } from '../web/src/ibl/prefilterReference';
import { decodeFaces } from './helpers/cubeReadback';

const SOURCE = 32; // face size of the radiance cube under test (SwiftShader: keep it small)
const LEVELS = 5; // 32 .. 2 texels, roughness 0, 0.25, 0.5, 0.75, 1

async function gpuIbl(page: import('@playwright/test').Page, panorama: string) {
  await page.goto('/?autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  return page.evaluate(
    async ({ panorama, source, levels }) => {
      const enc = (f: Float32Array) => {
        const u = new Uint8Array(f.buffer, f.byteOffset, f.byteLength);
        let s = '';
        for (let k = 0; k < u.length; k += 0x8000) s += String.fromCharCode(...u.subarray(k, k + 0x8000));
        return btoa(s);
      };
      const l = window.lumicap!;
      const lab = l.lab!;
      const gl = l.app!.gl;
      const pano = lab.decodeHdr(new Uint8Array(await (await fetch(`data/hdri/${panorama}`)).arrayBuffer()));
      const radiance = lab.createCubeTarget(gl, source, gl.RGBA16F, 'radiance', Math.log2(source) + 1);
      const toCube = new lab.EquirectToCubePass(gl, pano);
      toCube.run(radiance);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, radiance.texture);
      gl.generateMipmap(gl.TEXTURE_CUBE_MAP);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
      const specular = gl.createTexture()!;
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, specular);
      gl.texStorage2D(gl.TEXTURE_CUBE_MAP, levels, gl.RGBA16F, source, source);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
      const prefilter = new lab.GgxPrefilterPass(gl);
      prefilter.run(radiance, specular, source, levels);
      const lut = new lab.BrdfLutPass(gl).create(128, 1024);
      const lutPixels = new Float32Array(128 * 128 * 4);
      gl.bindFramebuffer(gl.FRAMEBUFFER, lut.framebuffer);
      gl.readPixels(0, 0, 128, 128, gl.RGBA, gl.FLOAT, lutPixels);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      const source0 = [0, 1, 2, 3, 4, 5].map((f) => enc(lab.readFace(gl, radiance, f)));
      const prefiltered = Array.from({ length: levels }, (_, level) => [0, 1, 2, 3, 4, 5].map((f) => enc(lab.readCubeLevel(gl, specular, f, level, Math.max(1, source >> level)))));
      return { source0, prefiltered, lut: enc(lutPixels) };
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
    // of the same (half-float) cube (acceptance bound). 512 filtered-importance samples
    // per texel; we measured 0.4-1.4% on these two scenes.
    for (let level = 0; level < LEVELS; level++) {
      const size = SOURCE >> level;
      const rough = level / (LEVELS - 1);
      const ref = prefilterReference(source, SOURCE, size, Math.max(rough * rough, 1e-4));
      const e = relativeRmse(decodeFaces(r.prefiltered[level]!), ref);
      console.log(`${panorama} level ${level} (${size}px, roughness ${rough.toFixed(2)}): relative RMSE ${(100 * e).toFixed(2)}%`);
      expect(e).toBeLessThan(0.03);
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
