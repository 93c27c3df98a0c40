// One glTF model rendered two ways from the same view and the same light, for the golden
// images and the glTF corpus test (e2e/golden.spec.ts, e2e/gltf-corpus.spec.ts):
//  - lumicap: the core's loader and ObjectRenderer, lit by a probe made from a panorama
//    (EquirectToCubePass, IblProcessor), through the sRGB response, as the app draws it;
//  - three.js, the independent renderer (and decoder: its DRACOLoader and MeshoptDecoder): GLTFLoader's own materials (MeshStandardMaterial,
//    MeshPhysicalMaterial or MeshBasicMaterial as the file asks), scene.environment = the
//    same panorama through PMREMGenerator, linear lighting, sRGB output.
// Both stand the model on the origin, scaled as the app places it (standingTransform),
// seen from 1 m at eye height 0.175 m with a 500 px focal length, and return RGBA8 rows
// bottom-up (readPixels order); alpha is 0 where the object is not.
import {
  AnimationMixer, Box3, DataTexture, EquirectangularReflectionMapping, FloatType, LinearFilter, LinearSRGBColorSpace, Matrix4, NoToneMapping, PMREMGenerator, PerspectiveCamera,
  RGBAFormat, SRGBColorSpace, Scene, WebGLRenderer,
} from 'three';
import { DRACOLoader } from 'three/examples/jsm/loaders/DRACOLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';
import type { Panorama } from '../common/panorama';
import type { LumicapCoreModule } from '../core/lumicap_core';
import type { GpuContext } from '../gpu/gpuContext';
import { EquirectToCubePass } from '../gpu/passes/equirectToCube';
import { createCubeTarget } from '../gpu/targets';
import { createForwardResponseTexture } from '../capture/inverseResponseTexture';
import { IblProcessor } from '../ibl/iblProcessor';
import { cameraFromWorld, clipFromCamera, multiply } from '../render/cameraMatrices';
import { loadGltfAsset } from '../render/gltfAsset';
import { ObjectRenderer } from '../render/objectRenderer';
import { GltfAnimator } from '../render/gltfAnimation';
import { standingTransform } from '../render/placement';
import { THREE_DRACO_PATH } from './threeDraco';

import { DEFAULT_MODEL_VIEW, FOCAL_PX, type ModelView, POSE } from './modelView';

export { DEFAULT_MODEL_VIEW, type ModelView } from './modelView';
/** The probe's face size (the golden images' references were made at 64). */
const PROBE_SIZE = 64;

/** A pose to draw instead of the rest pose: `seconds` into animation `clip`. */
export interface AnimationTime {
  clip: number;
  seconds: number;
}

/**
 * lumicap's render; the loader's error (a refusal) rejects with its message. `scale`: the
 * placement's (world metres per model unit).
 */
export async function renderWithLumicap(gl: WebGL2RenderingContext, gpu: GpuContext, core: LumicapCoreModule, url: string, panorama: Panorama, view: ModelView = DEFAULT_MODEL_VIEW, at?: AnimationTime): Promise<{ rgba: Uint8Array; warnings: string[]; scale: number }> {
  const size = view.size;
  const model = await loadGltfAsset(core, url);
  const cube = createCubeTarget(gl, PROBE_SIZE, gl.RGBA16F, 'model render probe', Math.log2(PROBE_SIZE) + 1);
  new EquirectToCubePass(gpu, panorama).run(cube);
  const ibl = new IblProcessor(gpu);
  const lighting = ibl.process(cube, null);
  const r = new ObjectRenderer(gpu);
  await r.setModel(model);
  if (at) r.setPose(new GltfAnimator(model).pose(at.clip, at.seconds));  // placed by the rest bounds, as the app does
  const worldFromObject = standingTransform({ min: r.boundsMin, max: r.boundsMax }, [0, 0, 0]);
  const k = { fx: FOCAL_PX, fy: FOCAL_PX, cx: size / 2, cy: size / 2, width: size, height: size };
  const forward = createForwardResponseTexture(gl, { kind: 'named', name: 'srgb' });
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  gl.viewport(0, 0, size, size);
  gl.clearColor(0, 0, 0, 0);
  gl.clear(gl.COLOR_BUFFER_BIT);
  r.draw({
    clipFromWorld: multiply(clipFromCamera(k), cameraFromWorld(POSE)), cameraPosition: POSE.position, worldFromObject,
    a: { lighting, scale: 1 }, b: { lighting, scale: 1 }, mixB: 0, brdfLut: ibl.brdfLut, forwardResponse: forward, exposureSeconds: view.exposureSeconds,
  });
  const rgba = new Uint8Array(size * size * 4);
  gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
  r.dispose();
  ibl.release(lighting);
  ibl.dispose();
  gl.deleteTexture(forward);
  gl.deleteTexture(cube.texture);
  return { rgba, warnings: model.warnings, scale: Math.hypot(worldFromObject[0]!, worldFromObject[1]!, worldFromObject[2]!) };
}

/**
 * The panorama in three.js's equirect convention. lumicap's (equirect.glsl) has
 * u = atan(x, -z) / 2pi + 1/2 with row 0 at the top; three.js's equirectUv has
 * u = atan(z, x) / 2pi + 1/2, a quarter turn less, with v = 0 at the bottom (texture row 0).
 * So three's column i is lumicap's column i + W/4, and the rows are flipped.
 */
export function panoramaForThree(p: Panorama): Float32Array {
  const out = new Float32Array(p.width * p.height * 4);
  const shift = p.width / 4;
  for (let y = 0; y < p.height; y++) {
    for (let x = 0; x < p.width; x++) {
      const from = ((p.height - 1 - y) * p.width + ((x + shift) % p.width)) * 4;
      out.set(p.rgba.subarray(from, from + 4), (y * p.width + x) * 4);
    }
  }
  return out;
}

/** three.js's render of the same model, view and light. */
export async function renderWithThree(url: string, panorama: Panorama, view: ModelView = DEFAULT_MODEL_VIEW, at?: AnimationTime): Promise<Uint8Array> {
  const size = view.size;
  if (panorama.width % 4 !== 0) throw new Error('the panorama width must be a multiple of 4 (a quarter-turn shift)');
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = size;
  const renderer = new WebGLRenderer({ canvas, antialias: false, alpha: true, preserveDrawingBuffer: true });
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.toneMapping = NoToneMapping;
  renderer.setClearColor(0x000000, 0);
  const environment = new DataTexture(panoramaForThree(panorama), panorama.width, panorama.height, RGBAFormat, FloatType);
  environment.mapping = EquirectangularReflectionMapping;
  environment.colorSpace = LinearSRGBColorSpace;
  environment.minFilter = environment.magFilter = LinearFilter;
  environment.needsUpdate = true;
  const pmrem = new PMREMGenerator(renderer);
  const target = pmrem.fromEquirectangular(environment);
  const scene = new Scene();
  scene.environment = target.texture;
  scene.environmentIntensity = view.exposureSeconds;
  // Compressed geometry through three.js's own decoders (Google's Draco wasm build served
  // at vite.config.ts's THREE_DRACO_PATH, zeux's meshopt decoder), not lumicap's core.
  const draco = new DRACOLoader().setDecoderPath(new URL(THREE_DRACO_PATH, location.href).href);
  const loader = new GLTFLoader().setDRACOLoader(draco).setMeshoptDecoder(MeshoptDecoder);
  const gltf = await loader.loadAsync(new URL(url, location.href).href).finally(() => draco.dispose());
  const root = gltf.scene;
  // lumicap draws no punctual lights (KHR_lights_punctual is warned about, not drawn).
  const lights: import('three').Object3D[] = [];
  root.traverse((o) => void ((o as { isLight?: boolean }).isLight && lights.push(o)));
  for (const l of lights) l.removeFromParent();
  // The same placement as lumicap's: the bounds of every vertex with its nodes' transforms.
  root.updateMatrixWorld(true);
  const box = new Box3().setFromObject(root, true);
  const lumicapBounds = { min: box.min.toArray(), max: box.max.toArray() };
  const placed = new Scene();
  placed.matrixAutoUpdate = false;
  placed.matrix = new Matrix4().fromArray(standingTransform(lumicapBounds, [0, 0, 0]));
  placed.add(root);
  scene.add(placed);
  if (at) {
    // Posed after the placement's bounds were taken at rest (lumicap places by its rest bounds).
    const mixer = new AnimationMixer(root);
    mixer.clipAction(gltf.animations[at.clip]!).play();
    mixer.setTime(at.seconds);
  }
  const camera = new PerspectiveCamera((2 * Math.atan(size / 2 / FOCAL_PX) * 180) / Math.PI, 1, 0.01, 100);
  camera.position.set(...POSE.position);
  camera.quaternion.set(...POSE.orientation);
  renderer.render(scene, camera);
  const gl = renderer.getContext();
  const rgba = new Uint8Array(size * size * 4);
  gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
  target.dispose();
  pmrem.dispose();
  environment.dispose();
  renderer.dispose();
  renderer.forceContextLoss();
  return rgba;
}
