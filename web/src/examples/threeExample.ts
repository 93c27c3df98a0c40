// The three.js example (web/examples/three.html): lumicap captures a replayed session and
// its adapter lights a three.js scene; beside it, lumicap's own shading of the same probe,
// spheres and exposure, and their agreement in dB. lumicap is used only through the
// library's public entries (lib/index.ts, lib/three.ts), as a user's page would.
import {
  Color, LinearSRGBColorSpace, Mesh, MeshStandardMaterial, NoToneMapping, PerspectiveCamera, SRGBColorSpace, Scene, SphereGeometry, WebGLRenderer,
} from 'three';
import { EXRLoader } from 'three/examples/jsm/loaders/EXRLoader.js';
import { HDRLoader } from 'three/examples/jsm/loaders/HDRLoader.js';
import { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';
import { type ExportFormat, Lumicap, PREVIEW_CAMERA, previewSphereCentre } from '../lib/index';
import { LumicapEnvironment } from '../lib/three';
import { toBase64 } from '../common/base64';
import { downloadBytes } from '../ui/download';
import { objectPixelAgreement } from './agreement';
import { EXAMPLE_MATERIALS } from './exampleMaterials';

const SIZE = 128;
const params = new URLSearchParams(location.search);
const status = document.getElementById('status')!;
const say = (text: string) => (status.textContent = text);

const threeCanvas = document.getElementById('three') as HTMLCanvasElement;
const lumicapCanvas = document.getElementById('lumicap') as HTMLCanvasElement;
const width = EXAMPLE_MATERIALS.length * SIZE;
threeCanvas.width = lumicapCanvas.width = width;
threeCanvas.height = lumicapCanvas.height = SIZE;

// three.js: linear lighting, sRGB output, no tone mapping (lumicap's preview is the same).
const renderer = new WebGLRenderer({ canvas: threeCanvas, antialias: false, alpha: true, preserveDrawingBuffer: true });
renderer.outputColorSpace = SRGBColorSpace;
renderer.toneMapping = NoToneMapping;
renderer.setClearColor(0x000000, 0);
const scene = new Scene();
const f = PREVIEW_CAMERA.focalPerSize * SIZE;
const camera = new PerspectiveCamera((2 * Math.atan(SIZE / 2 / f) * 180) / Math.PI, width / SIZE, 0.02, 100);
camera.position.set(...PREVIEW_CAMERA.position);
EXAMPLE_MATERIALS.forEach((m, i) => {
  const material = new MeshStandardMaterial({ color: new Color().setRGB(...m.baseColor, LinearSRGBColorSpace), metalness: m.metallic, roughness: m.roughness });
  const sphere = new Mesh(new SphereGeometry(PREVIEW_CAMERA.radiusMetres, 96, 48), material);
  sphere.position.set(...previewSphereCentre(i, EXAMPLE_MATERIALS.length));
  scene.add(sphere);
});

const shared = params.get('shared') === '1';
const lumicap = await Lumicap.create(shared ? { gl: renderer.getContext() as WebGL2RenderingContext, sharedContext: () => renderer.resetState() } : {});
const environment = new LumicapEnvironment(lumicap, renderer, { follow: 'nearest', at: [0, 0] });
let exposure = 1;

async function showLumicap(probe: number): Promise<Uint8Array> {
  const { rgba } = await lumicap.previewProbe(probe, EXAMPLE_MATERIALS, { size: SIZE, exposure });
  const ctx = lumicapCanvas.getContext('2d')!;
  const img = ctx.createImageData(width, SIZE);
  for (let y = 0; y < SIZE; y++) img.data.set(rgba.subarray((SIZE - 1 - y) * width * 4, (SIZE - y) * width * 4), y * width * 4);
  ctx.putImageData(img, 0, 0);
  return rgba;
}

function threePixels(): Uint8Array {
  renderer.render(scene, camera);
  const gl = renderer.getContext();
  const px = new Uint8Array(width * SIZE * 4);
  gl.readPixels(0, 0, width, SIZE, gl.RGBA, gl.UNSIGNED_BYTE, px);
  return px;
}

let lastAgreement: ReturnType<typeof objectPixelAgreement> | null = null;
environment.onChange = async (texture) => {
  scene.environment = texture;
  // The same exposure in both: the last captured frame's (radiance x exposure = the camera's linear pixel).
  exposure = lumicap.pipeline?.capture.frameExposureSeconds ?? 1;
  scene.environmentIntensity = exposure;
  const three = threePixels();
  const own = await showLumicap(environment.probe);
  lastAgreement = objectPixelAgreement(three, own);
  document.getElementById('agreement')!.textContent = `probe ${environment.probe}: three.js vs lumicap ${lastAgreement.db.toFixed(1)} dB (20 log10(rms / 255) over ${lastAgreement.pixels} object pixels)`;
};

for (const format of ['hdr', 'exr', 'ktx2'] as const) {
  document.getElementById(`export-${format}`)!.addEventListener('click', async () => downloadBytes(`probe-${environment.probe}.${format}`, await lumicap.exportProbe(environment.probe, format)));
}
document.getElementById('export-zip')!.addEventListener('click', async () => downloadBytes('lumicap-probes.zip', await lumicap.exportSession()));

/** An export read back by three.js's own loader: its pixels as float32 (and mip levels for KTX2). */
async function readBack(format: ExportFormat): Promise<{ width: number; height: number; levels: Float32Array[] }> {
  const bytes = await lumicap.exportProbe(environment.probe, format);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  const { FloatType, DataUtils } = await import('three');
  if (format === 'hdr' || format === 'exr') {
    const loader = format === 'hdr' ? new HDRLoader() : new EXRLoader();
    loader.setDataType(FloatType);
    const t = loader.parse(buffer) as unknown as { width: number; height: number; data: Float32Array };
    return { width: t.width, height: t.height, levels: [t.data] };
  }
  const loader = new KTX2Loader().detectSupport(renderer);
  const texture = await new Promise<{ mipmaps: Array<{ data: Uint16Array; width: number; height: number }> }>((resolve, reject) => loader.parse(buffer, resolve as never, reject));
  loader.dispose();
  const levels = texture.mipmaps.map((m) => Float32Array.from(m.data, (h) => DataUtils.fromHalfFloat(h)));
  return { width: texture.mipmaps[0]!.width, height: texture.mipmaps[0]!.height, levels };
}


declare global {
  interface Window {
    lumicapExample?: unknown;
  }
}

// For tests: the page's state and raw pixels (base64 of the typed arrays).
window.lumicapExample = {
  probe: () => environment.probe,
  agreement: () => lastAgreement,
  renders: () => ({ width, height: SIZE, three: toBase64(threePixels()), lumicap: null as string | null }),
  lumicapRender: async () => toBase64(await showLumicap(environment.probe)),
  snapshot: () => {
    const s = lumicap.readProbe(environment.probe);
    return { faceSize: s.faceSize, radiance: s.radiance.map(toBase64), specular: s.specular.map((l) => ({ size: l.size, faces: l.faces.map(toBase64) })), seenFraction: s.seenFraction };
  },
  readBack: async (format: ExportFormat) => {
    const r = await readBack(format);
    return { width: r.width, height: r.height, levels: r.levels.map(toBase64) };
  },
};

try {
  say('Capturing the session…');
  const source = await lumicap.openSession(params.get('session') ?? '../data/sessions/demo.zip');
  lumicap.play(source, { speed: 'max' });
  await lumicap.finished();
  lumicap.finishPendingWork(); // the last build's IBL (no frames come after the end to run it)
  await new Promise((r) => setTimeout(r, 0)); // the adapter's update after that lighting
  if (environment.probe < 0) throw new Error('the session ended without any probe getting lighting');
  for (const id of ['export-hdr', 'export-exr', 'export-ktx2', 'export-zip']) (document.getElementById(id) as HTMLButtonElement).disabled = false;
  say(`Done: ${lumicap.litProbes().length} probes lit; the scene shows probe ${environment.probe}${shared ? ' (lumicap on three.js’s context)' : ''}.`);
  document.body.dataset.ready = 'true';
} catch (e) {
  say(`Could not light the scene: ${(e as Error).message}`);
  document.body.dataset.error = (e as Error).message;
}
