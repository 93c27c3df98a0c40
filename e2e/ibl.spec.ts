// IBL processing on the GPU, as the app computes it (IblProcessor.process: the radiance
// cube's mip chain, the prefiltered specular cube, SH9 from the 64-px mip, the irradiance
// cube), against slow CPU references on 128-px cubes of four panoramas, two with a sun:
// the cube's energy against the panorama's, each mip level's against level 0, the
// prefilter read as shading reads it (common/specularLod.ts) against a brute-force GGX
// convolution, irradiance against brute-force hemisphere integration; and the split-sum
// BRDF lookup against the same samples in float64.
import { expect, test } from '@playwright/test';
import { faceSolidAngles, texelDirection } from '../web/src/common/cubeMath';
import { brdfScaleBias } from '../web/src/ibl/reference/brdfLutReference';
import { prefilterReference } from '../web/src/ibl/reference/prefilterReference';
import { bruteForceIrradiance, projectSh9 } from '../web/src/ibl/reference/shReference';
import { sh9Irradiance } from '../web/src/ibl/sh9';
import { decodeFaces } from './helpers/cubeReadback';
import { openLab } from './helpers/lab';

const SIZE = 128; // the app's face size
const GRID = 16; // directions per face side at which the prefilter is compared (1536)
// Directions per face side at which irradiance is read: not the 16-px irradiance cube's
// texel centres, so its interpolation between texels is measured too.
const IRRADIANCE_GRID = 12;
const ISSUE_ROUGHNESS = [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]; // the bench's list
// The list's 0.2, 0.3, 0.4 and 0.6 fall within 0.02 of the stored nodes (r = 0.087, 0.184,
// 0.29, 0.42, 0.59, 0.76 and 1, the irradiance cube: common/specularLod.ts), where shading
// reads one level; these fall between two, where it mixes them.
const BETWEEN_NODES = [0.15, 0.25, 0.35];
const ROUGHNESS = [...ISSUE_ROUGHNESS, ...BETWEEN_NODES];

async function gpuIbl(page: import('@playwright/test').Page, panorama: string | null) {
  await openLab(page);
  return page.evaluate(
    async ({ panorama, size, grid, irradianceGrid, roughness }) => {
      const { gl, gpu, blocks: lab } = window.lumicapLab!;
      const enc = lab.floatsToBase64;
      const pano = panorama
        ? lab.decodeHdr(new Uint8Array(await (await fetch(`data/hdri/${panorama}`)).arrayBuffer()))
        : { width: 8, height: 4, rgba: new Float32Array(8 * 4 * 4).fill(2.5) }; // the white furnace
      const levels = Math.log2(size) + 1;
      const cube = (label: string) => lab.createCubeTarget(gl, size, gl.RGBA16F, label, levels);
      const toCube = new lab.EquirectToCubePass(gpu, pano);
      const radiance = cube('radiance');
      toCube.run(radiance);
      const ibl = new lab.IblProcessor(gpu);
      const lighting = ibl.process(radiance, null);
      const readLevels = (t: WebGLTexture) => Array.from({ length: levels }, (_, l) => [0, 1, 2, 3, 4, 5].map((f) => enc(lab.readCubeLevel(gl, t, f, l, size >> l))));
      const chain = readLevels(radiance.texture);
      // The driver's equal-weight chain on the same cube, to show what the test tells apart.
      const boxed = cube('generateMipmap');
      toCube.run(boxed);
      lab.generateCubeMips(gl, boxed.texture);
      const generateMipmapChain = readLevels(boxed.texture);
      const specular = lab.sampleSpecularGrid(gpu, lighting, grid, roughness).map(enc);
      const coefficients = ibl.readSh9(lighting);
      const irradiance = enc(lab.sampleIrradianceGrid(gpu, lighting, irradianceGrid));
      const lut = new lab.BrdfLutPass(gpu).create(128, 1024);
      const lutPixels = new Float32Array(128 * 128 * 4);
      gl.bindFramebuffer(gl.FRAMEBUFFER, lut.framebuffer);
      gl.readPixels(0, 0, 128, 128, gl.RGBA, gl.FLOAT, lutPixels);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      return { panoramaMean: lab.panoramaMeanRadiance(pano), chain, generateMipmapChain, specular, coefficients, irradiance, lut: enc(lutPixels) };
    },
    { panorama, size: SIZE, grid: GRID, irradianceGrid: IRRADIANCE_GRID, roughness: ROUGHNESS },
  );
}

/** Solid-angle-weighted mean luminance of six float RGBA faces. */
function meanLuminance(faces: Float32Array[], n: number): number {
  const omega = faceSolidAngles(n);
  let sum = 0;
  for (const f of faces) for (let t = 0; t < n * n; t++) sum += (0.2126 * f[4 * t]! + 0.7152 * f[4 * t + 1]! + 0.0722 * f[4 * t + 2]!) * omega[t]!;
  return sum / (4 * Math.PI);
}

/** Relative RMSE (RGB) of grid samples laid out (6 grid) x grid against grid x grid reference faces. */
function gridError(samples: Float32Array, reference: Float32Array[], grid: number): number {
  let sq = 0;
  let ref = 0;
  for (let f = 0; f < 6; f++) for (let j = 0; j < grid; j++) for (let i = 0; i < grid; i++) for (let c = 0; c < 3; c++) {
    const got = samples[(j * 6 * grid + f * grid + i) * 4 + c]!;
    const want = reference[f]![(j * grid + i) * 4 + c]!;
    sq += (got - want) ** 2;
    ref += want ** 2;
  }
  return Math.sqrt(sq / ref);
}

// Bounds per scene. Energy: the issue's 0.5%. Irradiance cube: the issue's 1%. Prefilter:
// the issue asks every roughness within 3% (no sun) and 8% (a sun). The reference splits
// texels under a lobe narrower than two texels and reads them bilinearly, as the mirror
// is read (prefilterReference.ts; a sum over texel centres put a one-texel sun 2.5-18%
// off by where it fell on the grid). Measured here (SwiftShader), with the compact
// sources shaded as lights (common/compactSources.ts; under a lobe narrower than the
// light, its five sigma points): lebombo 0.7-1.9% and kiara 0.9-2.5% (meet it; kiara had
// been 3.2% at r = 0.8 while the last mip held r = 1 and r = 0.8 mixed it with r = 0.59:
// mixing those two exact lobes is itself 3.5% off; now the last mip holds r = 0.76 and r = 1
// is the irradiance cube, common/specularLod.ts); rooitou_park 0.3-3.4% and venice_sunset
// 0.5-3.3% (met; 3.4% and 3.3% at r = 0.05, where one widened lobe per light had been 51%
// and 3.8% off: widening puts too much of a sun in the lobe's tail); bound 5% there, inside
// the issue's 8%, so a regression of the sigma points fails.
// Between two nodes (r = 0.15, 0.25, 0.35, not on the issue's list) the sunless maps are
// further off: lebombo 2.4-3.8%, kiara 3.4-6.3% (the sun scenes 0.6-1.8%; their light is
// shaded at the exact roughness). Mixing two exact brute-force lobes by the spread-
// matched weight is itself 4-7% off there, and the weight that fits each map best is
// larger (0.64-0.69 for 0.48 at r = 0.15). Weights matching the log moment E[ln theta]
// (what an l^-2 SH power spectrum of real illumination suggests; Dror, Willsky and
// Adelson 2004) fit those exact lobes within 0.03, but on the stored levels they lost
// more than they gained (kiara r = 0.15 6.3 -> 4.9%, r = 0.1 2.0 -> 3.1%, r = 0.8 3.2 ->
// 3.4%): each stored level reads 0-5% rougher than its node, so mixing weights must be
// fitted to the stored levels, not to exact lobes. Bounds there: the measurement plus
// about a fifth.
const SCENES = [
  { file: 'lebombo_1k.hdr', between: 0.045, sun: false, prefilter: 0.03, sharpest: 0.03 },
  { file: 'kiara_1_dawn_1k.hdr', between: 0.076, sun: false, prefilter: 0.03, sharpest: 0.03 },
  { file: 'rooitou_park_1k.hdr', between: 0.021, sun: true, prefilter: 0.05, sharpest: 0.05 },
  { file: 'venice_sunset_1k.hdr', between: 0.022, sun: true, prefilter: 0.05, sharpest: 0.05 },
];

for (const scene of SCENES) {
  test(`IBL as the app computes it matches its references (${scene.file})`, async ({ page }) => {
    test.setTimeout(300000);
    const r = await gpuIbl(page, scene.file);
    const chain = r.chain.map(decodeFaces);
    const source = chain[0]!;
    // Energy: the cube holds the panorama's mean radiance (area integration), and no mip
    // level gains or loses energy (solid-angle downsampling).
    const pano = r.panoramaMean;
    const panoLum = 0.2126 * pano[0] + 0.7152 * pano[1] + 0.0722 * pano[2];
    const cubeLum = meanLuminance(source, SIZE);
    console.log(`${scene.file}: cube mean luminance / panorama's ${(cubeLum / panoLum).toFixed(5)}`);
    expect(Math.abs(cubeLum / panoLum - 1)).toBeLessThan(0.005);
    const gains = chain.map((faces, l) => meanLuminance(faces, SIZE >> l) / cubeLum - 1);
    const driverGains = r.generateMipmapChain.map((b, l) => meanLuminance(decodeFaces(b), SIZE >> l) / cubeLum - 1);
    console.log(`${scene.file}: energy gain per mip level, solid-angle chain [${gains.map((g) => (100 * g).toFixed(2)).join(' ')}]%, generateMipmap [${driverGains.map((g) => (100 * g).toFixed(2)).join(' ')}]%`);
    for (const g of gains) expect(Math.abs(g)).toBeLessThan(0.005);
    // Prefilter, read at every roughness of the list at the LOD shading uses, against the
    // brute-force GGX convolution of the same half-float cube (every texel, n = v = r).
    const errors = ROUGHNESS.map((rough, k) => gridError(decodeFaces([r.specular[k]!])[0]!, prefilterReference(source, SIZE, GRID, rough * rough), GRID));
    console.log(`${scene.file}: prefilter relative RMSE by roughness [${errors.map((e, k) => `${ROUGHNESS[k]}: ${(100 * e).toFixed(2)}%`).join(', ')}]`);
    errors.forEach((e, k) => expect(e).toBeLessThan(ROUGHNESS[k] === 0.05 ? scene.sharpest : k >= ISSUE_ROUGHNESS.length ? scene.between : scene.prefilter));
    // Irradiance as the app's default diffuse read gives it (the residual's irradiance cube
    // plus the compact sources' cosine lobes) at directions off the cube's texel centres,
    // against brute-force integration over level 0; the issue's 1%.
    const irr = decodeFaces([r.irradiance])[0]!;
    const g = IRRADIANCE_GRID;
    let sq = 0;
    let ref = 0;
    for (let f = 0; f < 6; f++) for (let j = 0; j < g; j += 2) for (let i = 0; i < g; i += 2) {
      const b = bruteForceIrradiance(source, SIZE, texelDirection(f, i, j, g));
      for (let c = 0; c < 3; c++) (sq += (Math.PI * irr[(j * 6 * g + f * g + i) * 4 + c]! - b[c]!) ** 2), (ref += b[c]! ** 2);
    }
    console.log(`${scene.file}: irradiance (cube + sources) vs brute force: relative RMSE ${(100 * Math.sqrt(sq / ref)).toFixed(3)}%`);
    expect(Math.sqrt(sq / ref)).toBeLessThan(0.01);
    // SH9 as the app projects it (from the 64-px mip) against the CPU projection of level
    // 0: the solid-angle chain keeps the band-2 coefficients (generateMipmap's chain moved
    // them by 13-17% of the DC term on rooitou). Then order-2 SH's own error against brute
    // force, which no SH9 implementation avoids with a window or a sun (logged; bound 3%
    // without a sun, 12% with one: what band-limiting costs there, measured on the CPU).
    const cpu = projectSh9(source, SIZE);
    let worst = 0;
    for (let k = 0; k < 9; k++) for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(r.coefficients[k]![c]! - cpu[k]![c]!) / Math.abs(cpu[0]![c]!));
    console.log(`${scene.file}: SH9 (64-px mip, GPU) vs CPU projection of level 0: worst ${(100 * worst).toFixed(3)}% of the DC term`);
    expect(worst).toBeLessThan(0.01);
    let sq2 = 0;
    let ref2 = 0;
    for (let k = 0; k < 300; k++) {
      const z = 1 - (2 * (k + 0.5)) / 300;
      const rr = Math.sqrt(1 - z * z);
      const n = [rr * Math.cos(k * 2.399963), z, rr * Math.sin(k * 2.399963)];
      const e = sh9Irradiance(r.coefficients, n);
      const b = bruteForceIrradiance(source, SIZE, n);
      for (let c = 0; c < 3; c++) (sq2 += (e[c]! - b[c]!) ** 2), (ref2 += b[c]! ** 2);
    }
    console.log(`${scene.file}: SH9 irradiance vs brute force: relative RMSE ${(100 * Math.sqrt(sq2 / ref2)).toFixed(3)}%`);
    expect(Math.sqrt(sq2 / ref2)).toBeLessThan(scene.sun ? 0.12 : 0.03);
    if (scene.file === 'lebombo_1k.hdr') {
      // BRDF lookup: every texel within 1e-3 of the float64 evaluation with the same points.
      const lut = decodeFaces([r.lut])[0]!;
      let worstLut = 0;
      for (let j = 0; j < 128; j += 3) for (let i = 0; i < 128; i += 3) {
        const [a, b] = brdfScaleBias((i + 0.5) / 128, (j + 0.5) / 128, 1024);
        worstLut = Math.max(worstLut, Math.abs(lut[(j * 128 + i) * 4]! - a), Math.abs(lut[(j * 128 + i) * 4 + 1]! - b));
      }
      console.log(`BRDF lookup: largest difference to the CPU reference ${worstLut.toExponential(2)}`);
      expect(worstLut).toBeLessThan(1e-3);
    }
  });
}

test('white furnace: a constant radiance L gives SH9 irradiance pi L within 1e-4', async ({ page }) => {
  const r = await gpuIbl(page, null);
  for (const n of [[0, 1, 0], [1, 0, 0], [0, 0, -1], [0.6, 0, 0.8]]) {
    for (const v of sh9Irradiance(r.coefficients, n)) expect(Math.abs(v / (Math.PI * 2.5) - 1)).toBeLessThan(1e-4);
  }
});
