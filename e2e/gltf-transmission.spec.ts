// KHR_materials_transmission and KHR_materials_volume (issue #20), against a reference of
// our own: three.js refracts a screen-space copy of the scene drawn behind the object,
// which in these renders is empty, so it cannot be the reference here. lumicap shades
// transmission from the prefiltered environment (web/src/render/objectRenderer.ts,
// shaders/passes/pbrObject.frag), and that has an exact answer for a flat, clear sheet
// facing the camera: at ior 1 (F0 = 0) and roughness 0 the sheet passes the environment
// straight through, so each pixel shows the panorama along its own view ray, exposed
// and sRGB-encoded as the app shows the object (the CPU reference below, from the
// panorama file itself). A volume of thickness t with attenuationColor c after distance
// D multiplies that by c^(t s / D) per channel (Beer-Lambert; s the placement's scale).
//
// Bound: -30 dB over the sheet's pixels, as the glTF corpus. What legitimately differs:
// the GPU reads the environment from a 64-texel-per-face cube made from the panorama
// (resampled twice, bilinear) where the reference samples the 1k panorama directly, and
// the sheet's Fresnel at the view's largest angle (15 degrees off its normal) reflects
// ~0.1%. Negative controls: the sheet without transmission, and the volume without its
// attenuation, must fall outside the bound.
import fs from 'node:fs';
import { expect, test } from '@playwright/test';
import { srgbEncode } from '../web/src/common/cameraResponse';
import { decodeHdr, sampleEquirect } from '../web/src/common/panorama';
import { objectRmsDb } from '../web/src/lab/imageMetrics';
import { DEFAULT_MODEL_VIEW, FOCAL_PX, POSE } from '../web/src/lab/modelView';
import { openLab } from './helpers/lab';

// The lab's model view: camera at POSE looking down -Z (orientation identity).
const SIZE = DEFAULT_MODEL_VIEW.size;
const EXPOSURE = DEFAULT_MODEL_VIEW.exposureSeconds;
const HDRI = 'data/hdri/lebombo_1k.hdr';

/** A 1 x 1 m sheet in the XY plane facing +Z (the camera), one material, as a .gltf with its buffer inline. */
function sheet(material: Record<string, unknown>, extensions: string[]): string {
  const positions = new Float32Array([-0.5, 0, 0, 0.5, 0, 0, 0.5, 1, 0, -0.5, 1, 0]);
  const normals = new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]);
  const uvs = new Float32Array([0, 1, 1, 1, 1, 0, 0, 0]);
  const indices = new Uint16Array([0, 1, 2, 0, 2, 3]);
  const parts = [positions, normals, uvs, indices].map((a) => Buffer.from(a.buffer));
  const bin = Buffer.concat(parts);
  let offset = 0;
  const views = parts.map((p) => ({ buffer: 0, byteOffset: (offset += p.length) - p.length, byteLength: p.length }));
  return JSON.stringify({
    asset: { version: '2.0' },
    extensionsUsed: extensions,
    buffers: [{ byteLength: bin.length, uri: `data:application/octet-stream;base64,${bin.toString('base64')}` }],
    bufferViews: views,
    accessors: [
      { bufferView: 0, componentType: 5126, count: 4, type: 'VEC3', min: [-0.5, 0, 0], max: [0.5, 1, 0] },
      { bufferView: 1, componentType: 5126, count: 4, type: 'VEC3' },
      { bufferView: 2, componentType: 5126, count: 4, type: 'VEC2' },
      { bufferView: 3, componentType: 5123, count: 6, type: 'SCALAR' },
    ],
    materials: [material],
    meshes: [{ primitives: [{ attributes: { POSITION: 0, NORMAL: 1, TEXCOORD_0: 2 }, indices: 3, material: 0 }] }],
    nodes: [{ mesh: 0 }],
    scenes: [{ nodes: [0] }],
    scene: 0,
  });
}

const clear = (extensions: Record<string, unknown>) => ({
  name: 'clear sheet', doubleSided: true,
  pbrMetallicRoughness: { baseColorFactor: [1, 1, 1, 1], metallicFactor: 0, roughnessFactor: 0 },
  extensions: { KHR_materials_ior: { ior: 1 }, ...extensions },
});

/** The panorama along each pixel's view ray (readPixels order: rows bottom-up), times `gain` per channel, as RGBA8. */
function throughReference(alphaFrom: Uint8Array, gain: readonly number[]): Uint8Array {
  if (POSE.orientation.some((q, i) => q !== [0, 0, 0, 1][i])) throw new Error('the reference assumes the lab camera looks down -Z');
  const pano = decodeHdr(new Uint8Array(fs.readFileSync(`build/web/${HDRI}`)));
  const out = new Uint8Array(SIZE * SIZE * 4);
  const L = [0, 0, 0];
  for (let y = 0; y < SIZE; y++) {
    for (let x = 0; x < SIZE; x++) {
      const i = (y * SIZE + x) * 4;
      out[i + 3] = alphaFrom[i + 3]!;
      if (!alphaFrom[i + 3]) continue;
      const d = [(x + 0.5 - SIZE / 2) / FOCAL_PX, (y + 0.5 - SIZE / 2) / FOCAL_PX, -1];  // camera = world axes (POSE)
      const n = Math.hypot(d[0]!, d[1]!, d[2]!);
      sampleEquirect(pano, d[0]! / n, d[1]! / n, d[2]! / n, L);
      for (let c = 0; c < 3; c++) out[i + c] = Math.round(255 * srgbEncode(Math.min(1, EXPOSURE * L[c]! * gain[c]!)));
    }
  }
  return out;
}

async function render(page: import('@playwright/test').Page, gltf: string, name: string): Promise<{ rgba: Uint8Array; scale: number }> {
  const url = `data/models/${name}.gltf`;
  await page.route(`**/${url}`, (route) => route.fulfill({ status: 200, contentType: 'model/gltf+json', body: gltf }));
  const r = await page.evaluate(
    async ({ url, hdri }) => {
      const { gl, gpu, core, blocks } = window.lumicapLab!;
      const m = await blocks.loadModelRenders();
      const pano = blocks.decodeHdr(new Uint8Array(await (await fetch(hdri)).arrayBuffer()));
      const own = await m.renderWithLumicap(gl, gpu, core, url, pano);
      let s = '';
      for (let i = 0; i < own.rgba.length; i += 0x8000) s += String.fromCharCode(...own.rgba.subarray(i, i + 0x8000));
      return { b64: btoa(s), scale: own.scale };
    },
    { url, hdri: HDRI },
  );
  return { rgba: new Uint8Array(Buffer.from(r.b64, 'base64')), scale: r.scale };
}

test('KHR_materials_transmission: a clear sheet at ior 1 shows the environment behind it', async ({ page }) => {
  test.setTimeout(120000);
  await openLab(page);
  const through = await render(page, sheet(clear({ KHR_materials_transmission: { transmissionFactor: 1 } }), ['KHR_materials_ior', 'KHR_materials_transmission']), 'clear-sheet');
  const reference = throughReference(through.rgba, [1, 1, 1]);
  const agreement = objectRmsDb(through.rgba, reference);
  const opaque = await render(page, sheet(clear({}), ['KHR_materials_ior']), 'opaque-sheet');
  const control = objectRmsDb(opaque.rgba, reference);
  console.log(`clear sheet vs the panorama along each view ray: ${agreement.db.toFixed(1)} dB over ${agreement.pixels} pixels; the same sheet without transmission: ${control.db.toFixed(1)} dB`);
  expect(agreement.pixels).toBeGreaterThan(5000);
  expect(agreement.db).toBeLessThan(-30);
  expect(control.db).toBeGreaterThan(-30);
});

test('KHR_materials_volume: a clear slab attenuates by Beer-Lambert over its thickness', async ({ page }) => {
  test.setTimeout(120000);
  await openLab(page);
  // Thickness 0.5 m (mesh units), attenuation to (0.2, 0.6, 0.9) after 0.1 m (world): at
  // ior 1 the ray goes straight through, d = 0.5 s.
  const colour = [0.2, 0.6, 0.9];
  const volume = { KHR_materials_transmission: { transmissionFactor: 1 }, KHR_materials_volume: { thicknessFactor: 0.5, attenuationDistance: 0.1, attenuationColor: colour } };
  const slab = await render(page, sheet(clear(volume), ['KHR_materials_ior', 'KHR_materials_transmission', 'KHR_materials_volume']), 'slab');
  const d = 0.5 * slab.scale;
  const gain = colour.map((c) => c ** (d / 0.1));
  const agreement = objectRmsDb(slab.rgba, throughReference(slab.rgba, gain));
  const control = objectRmsDb(slab.rgba, throughReference(slab.rgba, [1, 1, 1]));
  console.log(`slab (path ${d.toFixed(3)} m, gains ${gain.map((g) => g.toFixed(3)).join(', ')}) vs the attenuated panorama: ${agreement.db.toFixed(1)} dB; vs the panorama unattenuated: ${control.db.toFixed(1)} dB`);
  expect(agreement.db).toBeLessThan(-30);
  expect(control.db).toBeGreaterThan(-30);
});
