// The glTF corpus (issue #20): real files from Debian's draco source (Khronos sample and
// test models, each made to show one feature) and gltfpack's outputs, fetched by set-up.
// Each either renders or is refused with a message naming the feature. What renders is
// compared with an independent renderer, three.js (GLTFLoader's own materials, the same
// panorama through PMREMGenerator, the same view and placement: web/src/lab/modelRenders.ts),
// on object pixels: 20 log10(rms / 255).
//
// Bound: -30 dB (3.2% of full scale RMS) for every feature class. What the two renderers
// legitimately differ in: three.js's PMREM against lumicap's prefilter (a few % at the
// sharp levels, npm run bench), its analytic DFG fit against our BRDF table, its
// irradiance from the roughest PMREM level against our irradiance cube, and edge
// rasterisation. Measured here (SwiftShader): -32.9 dB (assimp's Cameras, a plane seen at
// a grazing angle; TwoSidedPlane -35.6) to -59 dB; the issue suggested starting from -25 dB. Negative controls show the
// bound sees each feature: three.js drawing the same file without it (an edited copy)
// must fall outside it.
import { type Page, expect, test } from '@playwright/test';
import { objectRmsDb } from '../web/src/lab/imageMetrics';
import { openLab } from './helpers/lab';

const BOUND_DB = -30;
const D = 'data/models/';

interface Case {
  file: string;
  /** The feature class the model stands for. */
  feature: string;
  /** Refused: the message must contain this. */
  refused?: string;
  /** A loader warning that must be given. */
  warning?: string;
  /** Negative control: the file without the feature (three.js draws it; it must disagree). */
  without?: (j: Record<string, any>) => void;
  /** Why three.js is not compared (it draws this file differently by design). */
  noThree?: string;
  /** The file edited to show a feature no corpus file has (both renderers draw the edit). */
  make?: (j: Record<string, any>) => void;
}

const stripTextureTransforms = (j: Record<string, any>) => {
  const visit = (o: unknown): void => {
    if (!o || typeof o !== 'object') return;
    const rec = o as Record<string, any>;
    if (rec['extensions']?.['KHR_texture_transform']) delete rec['extensions']['KHR_texture_transform'];
    for (const v of Object.values(rec)) visit(v);
  };
  visit(j['materials']);
  j['extensionsUsed'] = (j['extensionsUsed'] ?? []).filter((e: string) => e !== 'KHR_texture_transform');
  j['extensionsRequired'] = (j['extensionsRequired'] ?? []).filter((e: string) => e !== 'KHR_texture_transform');
};

const CORPUS: Case[] = [
  { file: 'KhronosSampleModels/Duck/glTF_Binary/Duck.glb', feature: 'textured metal-rough (.glb)' },
  { file: 'Lantern/glTF/Lantern.gltf', feature: 'normal, emissive and metal-rough maps' },
  { file: 'KhronosSampleModels/TextureTransformTest/glTF/TextureTransformTest.gltf', feature: 'KHR_texture_transform', without: stripTextureTransforms },
  { file: 'glTF/TextureTransformTestWithRequired/TextureTransformTestWithRequired.gltf', feature: 'KHR_texture_transform, required' },
  {
    file: 'KhronosSampleModels/TextureSettingsTest/glTF/TextureSettingsTest.gltf', feature: 'sampler wrap modes',
    without: (j) => { for (const s of j['samplers']) (s.wrapS = 10497), (s.wrapT = 10497); },
  },
  {
    file: 'MultiUVTest/glTF/MultiUVTest.gltf', feature: 'TEXCOORD_1',
    without: (j) => { for (const m of j['materials']) if (m.emissiveTexture) m.emissiveTexture.texCoord = 0; },
  },
  {
    file: 'VertexColorTest/glTF/VertexColorTest.gltf', feature: 'COLOR_0',
    without: (j) => { for (const mesh of j['meshes']) for (const p of mesh.primitives) delete p.attributes.COLOR_0; },
  },
  {
    file: 'KhronosSampleModels/UnlitTest/glTF/UnlitTest.gltf', feature: 'KHR_materials_unlit',
    without: (j) => { for (const m of j['materials']) delete m.extensions; j['extensionsUsed'] = []; j['extensionsRequired'] = []; },
  },
  { file: 'KhronosSampleModels/SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf', feature: 'sparse accessors' },
  { file: 'gltfpack/Duck-quantised.glb', feature: 'KHR_mesh_quantization (gltfpack)' },
  { file: 'gltfpack/Lantern-quantised.glb', feature: 'KHR_mesh_quantization with dequantising UV transforms (gltfpack)' },
  { file: 'TwoSidedPlane/glTF/TwoSidedPlane.gltf', feature: 'a flat, double-sided model (size normalisation)' },
  { file: 'Triangle/glTF/Triangle.gltf', feature: 'no indices, no normals' },
  { file: 'Box/glTF_Binary/Box.glb', feature: 'plain .glb' },
  { file: 'KhronosSampleModels/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf', feature: 'morph targets (at rest; posing: gltf-animation.spec.ts)' },
  { file: 'CesiumMan/glTF_Binary/CesiumMan.glb', feature: 'skin and animation (at rest; posing: gltf-animation.spec.ts)' },
  { file: 'sphere_lights.gltf', feature: 'KHR_lights_punctual (used, not required)', warning: 'KHR_lights_punctual, which lumicap does not support: it is drawn without it' },
  {
    file: 'KhronosSampleModels/Duck/glTF/Duck.gltf', feature: 'KHR_materials_ior (the Duck at ior 2.5: F0 0.18)',
    make: (j) => {
      j['materials'][0].extensions = { KHR_materials_ior: { ior: 2.5 } };
      j['extensionsUsed'] = ['KHR_materials_ior'];
    },
    without: (j) => { delete j['materials'][0].extensions; },
  },
  {
    file: 'KhronosSampleModels/Duck/glTF/Duck.gltf', feature: 'KHR_materials_specular (strength 0.3, orange tint, the Duck\'s texture as colour)',
    make: (j) => {
      j['materials'][0].extensions = { KHR_materials_specular: { specularFactor: 0.3, specularColorFactor: [1, 0.3, 0.1], specularColorTexture: { index: 0 } } };
      j['materials'][0].pbrMetallicRoughness.roughnessFactor = 0.2;
      j['extensionsUsed'] = ['KHR_materials_specular'];
    },
    without: (j) => { delete j['materials'][0].extensions; },
  },
  {
    file: 'KhronosSampleModels/Duck/glTF/Duck.gltf', feature: 'KHR_materials_clearcoat (a glossy coat, roughness 0.05, over the rough Duck)',
    make: (j) => {
      j['materials'][0].extensions = { KHR_materials_clearcoat: { clearcoatFactor: 1, clearcoatRoughnessFactor: 0.05 } };
      j['materials'][0].pbrMetallicRoughness.roughnessFactor = 0.8;
      j['extensionsUsed'] = ['KHR_materials_clearcoat'];
    },
    without: (j) => { delete j['materials'][0].extensions; },
  },
  {
    file: 'KhronosSampleModels/Duck/glTF/Duck.gltf', feature: 'KHR_materials_sheen (a white sheen, roughness 0.8, its colour textured, over a dark Duck)',
    make: (j) => {
      j['materials'][0].extensions = { KHR_materials_sheen: { sheenColorFactor: [1, 1, 1], sheenRoughnessFactor: 0.8, sheenColorTexture: { index: 0 } } };
      j['materials'][0].pbrMetallicRoughness.baseColorFactor = [0.15, 0.15, 0.15, 1];
      j['extensionsUsed'] = ['KHR_materials_sheen'];
    },
    without: (j) => { delete j['materials'][0].extensions; },
  },
  {
    // Nine distinct textures (one image through nine samplers) in nine slots: a material
    // gets eight texture units, so the last slot is drawn without its texture, said.
    file: 'KhronosSampleModels/Duck/glTF/Duck.gltf', feature: 'more distinct textures than a material\'s texture units',
    make: (j) => {
      const wraps = [10497, 33071, 33648];
      j['samplers'] = wraps.flatMap((s) => wraps.map((t) => ({ wrapS: s, wrapT: t })));
      j['textures'] = j['samplers'].map((_: unknown, i: number) => ({ source: 0, sampler: i }));
      const m = j['materials'][0];
      m.pbrMetallicRoughness.baseColorTexture = { index: 0 };
      m.pbrMetallicRoughness.metallicRoughnessTexture = { index: 1 };
      m.normalTexture = { index: 2 };
      m.occlusionTexture = { index: 3 };
      m.emissiveTexture = { index: 4 };
      m.extensions = {
        KHR_materials_specular: { specularTexture: { index: 5 }, specularColorTexture: { index: 6 } },
        KHR_materials_clearcoat: { clearcoatFactor: 1, clearcoatTexture: { index: 7 }, clearcoatRoughnessTexture: { index: 8 } },
      };
      j['extensionsUsed'] = ['KHR_materials_specular', 'KHR_materials_clearcoat'];
    },
    warning: 'has more distinct textures than the 8 units a material gets: drawn without its clearcoatRoughness texture',
    noThree: 'lumicap leaves one texture out by design (eight units per material), three.js does not',
  },
  { file: 'KhronosSampleModels/SheenCloth/glTF_Binary/SheenCloth.glb', feature: 'KHR_materials_sheen (Khronos sample: colour and roughness textures)' },
  // assimp's glTF 2.0 test models (Debian's assimp source).
  { file: 'assimp/BoxTextured-glTF/BoxTextured.gltf', feature: 'external .bin and image' },
  { file: 'assimp/BoxTextured-glTF-Embedded/BoxTextured.gltf', feature: 'data: URIs' },
  { file: 'assimp/BoxTextured-glTF-Binary/BoxTextured.glb', feature: '.glb with an embedded image' },
  { file: 'assimp/BoxTexcoords-glTF/boxTexcoords.gltf', feature: 'texture coordinates' },
  { file: 'assimp/cameras/Cameras.gltf', feature: 'a scene with cameras' },
  { file: 'assimp/issue_3269/texcoord_crash.gltf', feature: 'the texcoord crash case (assimp issue 3269)' },
  { file: 'assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf', feature: 'TRIANGLE_STRIP' },
  { file: 'assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf', feature: 'TRIANGLE_FAN' },
  { file: 'assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf', feature: 'indexed TRIANGLE_FAN' },
  { file: 'assimp/2CylinderEngine-glTF-Binary/2CylinderEngine.glb', feature: '115 primitives, 85k vertices' },
  { file: 'assimp/simple_skin/simple_skin.gltf', feature: 'skin (at rest)' },
  {
    file: 'assimp/BoxBadNormals-glTF-Binary/BoxBadNormals.glb', feature: 'zero-length normals', warning: '4 of 24 vertices had a zero-length NORMAL',
    noThree: 'three.js shades the zero normals black; lumicap gives them their faces\' normal',
  },
  {
    file: 'assimp/ClearCoat-glTF/ClearCoatTest.gltf', feature: 'KHR_materials_clearcoat (factors, textures and coat normal maps)',
    without: (j) => { for (const m of j['materials']) delete m.extensions?.KHR_materials_clearcoat; },
  },
  {
    file: 'assimp/BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf', feature: 'KHR_materials_pbrSpecularGlossiness',
    noThree: 'three.js no longer implements spec-gloss (checked against its metal-rough twin below)',
  },
  // tinygltf's test models (Debian's tinygltf source).
  { file: 'tinygltf/Cube/Cube.gltf', feature: 'textured cube' },
  { file: 'tinygltf/Cube-texture-ext/Cube-textransform.gltf', feature: 'KHR_texture_transform on a cube' },
  { file: 'tinygltf/CubeImageUriSpaces/CubeImageUriMultipleSpaces.gltf', feature: 'image URIs with leading and repeated spaces' },
  { file: 'tinygltf/box01.glb', feature: '.glb' },
  { file: 'tinygltf/Extensions-issue97/test.gltf', feature: 'an unknown vendor extension (used)', warning: 'VENDOR_material_some_ext, which lumicap does not support' },
  { file: 'tinygltf/SparseMorphTargets-issue280/singleBlendshapeCube_sparse.glb', feature: 'sparse morph targets (at rest)' },
  // Compressed geometry: lumicap decodes in its core (Draco and meshoptimizer compiled to
  // wasm), three.js with its own decoders (DRACOLoader's wasm, MeshoptDecoder).
  { file: 'Box/glTF_Binary/Box_Draco.glb', feature: 'KHR_draco_mesh_compression' },
  { file: 'assimp/draco/2CylinderEngine.gltf', feature: 'KHR_draco_mesh_compression, 115 primitives, external .bin' },
  { file: 'gltfpack/Duck-meshopt.glb', feature: 'EXT_meshopt_compression (gltfpack -c)' },
  { file: 'gltfpack/Lantern-meshopt-cc.glb', feature: 'EXT_meshopt_compression with the OCTAHEDRAL filter (gltfpack -cc)' },
  { file: 'gltfpack/CesiumMan-meshopt-cc.glb', feature: 'EXT_meshopt_compression of a skinned, animated model (QUATERNION filter)' },
];

type Renders = { lumicap: string | null; three: string | null; error: string; warnings: string[] };

/** Renders `url` with lumicap and (when `withThree`) three.js; RGBA8 as base64. */
async function render(page: Page, url: string, withThree: boolean, withLumicap = true): Promise<Renders> {
  return page.evaluate(
    async ({ url, withThree, withLumicap }) => {
      const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
      const m = await lab.loadModelRenders();
      const pano = lab.decodeHdr(new Uint8Array(await (await fetch('data/hdri/lebombo_1k.hdr')).arrayBuffer()));
      const b64 = (px: Uint8Array) => {
        let s = '';
        for (let i = 0; i < px.length; i += 0x8000) s += String.fromCharCode(...px.subarray(i, i + 0x8000));
        return btoa(s);
      };
      const out: Renders = { lumicap: null, three: null, error: '', warnings: [] };
      if (withLumicap) {
        try {
          const own = await m.renderWithLumicap(gl, gpu, core, url, pano);
          out.lumicap = b64(own.rgba);
          out.warnings = own.warnings;
        } catch (e) {
          out.error = (e as Error).message;
        }
      }
      if (withThree) out.three = b64(await m.renderWithThree(url, pano));
      return out;
    },
    { url, withThree, withLumicap },
  );
}

const pixels = (b64: string) => new Uint8Array(Buffer.from(b64, 'base64'));
const objectPixels = (px: Uint8Array) => px.reduce((n, v, i) => n + (i % 4 === 3 && v > 0 ? 1 : 0), 0);

/** Serves an edited copy of a .gltf beside the original (its relative URIs still resolve). */
async function serveEdited(page: Page, file: string, edit: (j: Record<string, any>) => void, suffix = 'without-feature'): Promise<string> {
  const original = await page.evaluate((u) => fetch(u).then((r) => r.text()), D + file);
  const json = JSON.parse(original) as Record<string, any>;
  edit(json);
  const url = D + file.replace(/\.gltf$/, `.${suffix}.gltf`);
  await page.route(`**/${url}`, (route) => route.fulfill({ status: 200, contentType: 'model/gltf+json', body: JSON.stringify(json) }));
  return url;
}

for (const c of CORPUS) {
  test(`glTF corpus: ${c.file} (${c.feature})`, async ({ page }) => {
    test.setTimeout(180000);
    await openLab(page);
    const url = c.make ? await serveEdited(page, c.file, c.make, 'with-feature') : D + c.file;
    const r = await render(page, url, !c.refused && !c.noThree);
    if (c.refused) {
      console.log(`${c.file}: refused: ${r.error}`);
      expect(r.error).toContain(c.refused);
      expect(r.lumicap).toBeNull();
      return;
    }
    expect(r.error).toBe('');
    const own = pixels(r.lumicap!);
    expect(objectPixels(own)).toBeGreaterThan(1000);
    if (c.warning) expect(r.warnings.join('\n')).toContain(c.warning);
    if (c.noThree) {
      console.log(`${c.file}: ${objectPixels(own)} object pixels; not compared with three.js: ${c.noThree}; warnings ${JSON.stringify(r.warnings)}`);
      return;
    }
    const agreement = objectRmsDb(own, pixels(r.three!));
    console.log(`${c.file}: ${agreement.pixels} object pixels, lumicap vs three.js ${agreement.db.toFixed(1)} dB; warnings ${JSON.stringify(r.warnings)}`);
    expect(agreement.db).toBeLessThan(BOUND_DB);
    if (c.without) {
      const edited = await serveEdited(page, c.file, (j) => (c.make?.(j), c.without!(j)));
      const without = await render(page, edited, true, false);
      const control = objectRmsDb(own, pixels(without.three!));
      console.log(`${c.file}: against three.js drawing it without ${c.feature}: ${control.db.toFixed(1)} dB`);
      expect(control.db).toBeGreaterThan(BOUND_DB);
    }
  });
}

// KHR_materials_pbrSpecularGlossiness, which three.js no longer implements: the sample
// pairs a spec-gloss bottle with a metal-rough one made to look the same, so the file with
// the spec-gloss bottle given the metal-rough material must render (nearly) the same.
// -30 dB: the two materials' textures are separate conversions of one asset, not equal.
test('glTF corpus: KHR_materials_pbrSpecularGlossiness renders as its metal-rough twin', async ({ page }) => {
  test.setTimeout(180000);
  await openLab(page);
  const file = 'KhronosSampleModels/SpecGlossVsMetalRough/glTF/SpecGlossVsMetalRough.gltf';
  const r = await render(page, D + file, false);
  expect(r.error).toBe('');
  const twin = await serveEdited(page, file, (j) => {
    const mr = j['materials'].findIndex((m: { name: string }) => m.name === 'BottleMat_MR');
    const sg = j['materials'].findIndex((m: { name: string }) => m.name === 'BottleMat_SpecGloss');
    for (const mesh of j['meshes']) for (const p of mesh.primitives) if (p.material === sg) p.material = mr;
  });
  const t = await render(page, twin, false);
  const same = objectRmsDb(pixels(r.lumicap!), pixels(t.lumicap!));
  console.log(`spec-gloss bottle vs the same bottle in metal-rough: ${same.db.toFixed(1)} dB over ${same.pixels} pixels`);
  expect(same.db).toBeLessThan(BOUND_DB);
  // And it can fail: the file's spec-gloss material ignored (the default material instead).
  const plain = await serveEdited(page, file, (j) => {
    const sg = j['materials'].findIndex((m: { name: string }) => m.name === 'BottleMat_SpecGloss');
    j['materials'][sg] = { name: 'plain' };
    j['extensionsRequired'] = [];
  });
  const p = await render(page, plain, false);
  const control = objectRmsDb(pixels(p.lumicap!), pixels(t.lumicap!));
  console.log(`the default material in its place: ${control.db.toFixed(1)} dB`);
  expect(control.db).toBeGreaterThan(BOUND_DB);
});

// assimp's and tinygltf's models that are broken on purpose, at the page: each refused,
// naming its defect.
const BROKEN: Array<[string, string]> = [
  ['assimp/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb', 'POSITION accessor 2 holds a non-finite value'],
  ['assimp/IncorrectVertexArrays/Cube.gltf', 'a triangle primitive has 35 indices, not a multiple of 3'],
  ['assimp/IndexOutOfRange/AllIndicesOutOfRange.gltf', 'index 65535 at position 0 is out of range for 24 vertices'],
  ['assimp/IndexOutOfRange/IndexOutOfRange.gltf', 'index 255 at position 0 is out of range for 24 vertices'],
  ['assimp/MissingBin/BoxTextured.gltf', 'BoxTextured0.bin: HTTP 404'],
  ['assimp/RecursiveNodes/RecursiveNodes.gltf', 'the node hierarchy has a cycle'],
  ['assimp/SchemaFailures/sceneWrongType.gltf', 'not valid glTF 2.0: scene must be a non-negative integer (it is a string)'],
  ['assimp/TestNoRootNode/NoScene.gltf', 'its scene has no node with a mesh'],
  ['assimp/TestNoRootNode/SceneWithoutNodes.gltf', 'its scene has no node with a mesh'],
  ['assimp/BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf', 'requires the glTF extension KHR_technique_webgl (custom shader techniques)'],
  ['assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf', 'the model has only points or lines (1 primitive)'],
  ['assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_08.gltf', 'the model has only points or lines (1 primitive)'],
  ['assimp/wrongTypes/badArray.gltf', 'meshes[0].primitives must be an array (it is an object)'],
  ['assimp/wrongTypes/badExtension.gltf', 'extensions.KHR_texture_transform must be an object (it is a string)'],
  ['assimp/wrongTypes/badNumber.gltf', 'materials[0].normalTexture.index is missing (required)'],
  ['assimp/wrongTypes/badObject.gltf', 'materials[0].pbrMetallicRoughness must be an object (it is an array)'],
  ['assimp/wrongTypes/badString.gltf', 'scenes[0].name must be a string (it is a number)'],
  ['assimp/wrongTypes/badUint.gltf', 'baseColorTexture.index must be a non-negative integer'],
  // tinygltf's bounds-checking models (Debian's tinygltf source).
  ['tinygltf/BoundsChecking/integer-out-of-bounds.gltf', 'bufferViews[0].byteLength is 1e300'],
  ['tinygltf/BoundsChecking/invalid-buffer-index.gltf', 'image[0] buffer "1" not found'],
  ['tinygltf/BoundsChecking/invalid-buffer-view-index.gltf', 'accessor[0] invalid bufferView'],
  ['tinygltf/BoundsChecking/invalid-primitive-indices.gltf', 'primitive indices accessor out of bounds'],
];

test('glTF corpus: assimp\'s and tinygltf\'s broken-on-purpose models are refused at the page, naming the defect', async ({ page }) => {
  test.setTimeout(180000);
  await page.goto('/?autoplay=0');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  for (const [file, message] of BROKEN) {
    const got = await page.evaluate((u) => window.lumicap!.loadModel(u).then(() => 'loaded', (e: Error) => e.message), `${D}${file}`);
    console.log(`${file}: ${got}`);
    expect(got, file).toContain(message);
  }
  // The object shown before stays.
  expect((await page.evaluate(() => window.lumicap!.state().model))?.name).toBe('Lantern.gltf');
});

// The page: the loader's warnings are listed under the object, a refusal is shown as the
// error with the previous object kept, and a model can be opened from the user's files.
test('the page shows a model\'s warnings and refusal, and opens a model from files', async ({ page }) => {
  test.setTimeout(180000);
  await page.goto(`/?autoplay=0&model=${D}sphere_lights.gltf`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await expect(page.locator('#model-status')).toHaveText('sphere_lights.gltf (1 warning)');
  await expect(page.locator('#model-warnings')).toContainText('KHR_lights_punctual');
  const refused = await page.evaluate((u) => window.lumicap!.loadModel(u).then(() => 'loaded', (e: Error) => e.message), `${D}assimp/BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf`);
  expect(refused).toContain('KHR_technique_webgl');
  expect((await page.evaluate(() => window.lumicap!.state().model))?.name).toBe('sphere_lights.gltf'); // kept
  // A .gltf with its .bin and image, chosen together.
  const dir = `build/web/${D}KhronosSampleModels/Duck/glTF/`;
  await page.locator('#model-file').setInputFiles([`${dir}Duck.gltf`, `${dir}Duck0.bin`, `${dir}DuckCM.png`]);
  await expect(page.locator('#model-status')).toHaveText('Duck.gltf');
  await expect(page.locator('#model-warnings')).toBeHidden();
  // Without its .bin: refused, naming the missing file; the Duck stays.
  await page.locator('#model-file').setInputFiles([`${dir}Duck.gltf`, `${dir}DuckCM.png`]);
  await expect(page.locator('#message')).toContainText('Duck0.bin, which was not among the chosen files');
  await expect(page.locator('#model-status')).toHaveText('Duck.gltf');
});
