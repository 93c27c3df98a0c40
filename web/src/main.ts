// App shell: WebGL2 canvas, the wasm core's build info and a core self-check.
// Frame sources, capture and rendering plug in here as they land.
import buildSizes from '../generated/build-info.json';
import { loadBrowserCore } from './core/browserCore';
import type { LoadedCore } from './core/coreModule';
import { runEccSelfCheck, type SelfCheckResult } from './core/selfCheck';
import { type GpuCapabilities, probeGpu } from './gpu/capabilities';
import { fillDefinitionList } from './ui/definitionList';

declare global {
  interface Window {
    lumicap?: {
      core: LoadedCore;
      gpu: GpuCapabilities;
      selfCheck: SelfCheckResult;
      runSelfCheck: (size: number, seed: number) => SelfCheckResult;
    };
  }
}

function byId(id: string): HTMLElement {
  const el = document.getElementById(id);
  if (!el) throw new Error(`page is missing #${id}`);
  return el;
}

function showError(text: string): void {
  const p = byId('message');
  p.textContent = text;
  p.hidden = false;
  document.body.dataset.error = text;
}

const mb = (bytes: number) => `${(bytes / 1e6).toFixed(2)} MB`;

async function main(): Promise<void> {
  const canvas = byId('view') as HTMLCanvasElement;
  const gl = canvas.getContext('webgl2', { antialias: false, premultipliedAlpha: false });
  const gpu = probeGpu(gl);
  fillDefinitionList(byId('gpu-info'), [
    ['WebGL2', gpu.webgl2 ? 'yes' : 'no', gpu.webgl2 ? 'good' : 'bad'],
    ...Object.entries(gpu.extensions).map(([n, ok]): [string, string, 'good' | 'bad'] => [n, ok ? 'yes' : 'no', ok ? 'good' : 'bad']),
    ['renderer', gpu.renderer],
    ['max cube face', `${gpu.maxCubeMapSize} px`],
  ]);
  if (gl) {
    gl.clearColor(0.05, 0.06, 0.08, 1);
    gl.clear(gl.COLOR_BUFFER_BIT);
  }
  if (gpu.missing.length > 0) showError(`This browser lacks ${gpu.missing.join(', ')}: HDR capture needs float render targets.`);

  const core = await loadBrowserCore();
  const info = core.module.buildInfo();
  fillDefinitionList(byId('build-info'), [
    ['lumicap core', info.coreVersion],
    ['OpenCV', info.opencvVersion],
    ['target', `${info.target} (${info.buildType})`],
    ['compiler', info.compiler],
    ['wasm size', `${mb(core.wasmBytes)} raw, ${mb(buildSizes.wasm.gzip)} gzip`],
    ['loader size', `${mb(buildSizes.js.raw)} raw, ${mb(buildSizes.js.gzip)} gzip`],
  ]);

  const check = runEccSelfCheck(core.module);
  fillDefinitionList(byId('self-check'), [
    ['ECC homography', check.ok ? `corner error ${check.cornerErrorPx.toFixed(4)} px` : `failed: ${check.error}`, check.ok && check.cornerErrorPx < 0.05 ? 'good' : 'bad'],
    ['correlation', check.correlation.toFixed(6)],
    ['time', `${check.milliseconds.toFixed(1)} ms (128x128)`],
  ]);
  window.lumicap = { core, gpu, selfCheck: check, runSelfCheck: (size, seed) => runEccSelfCheck(core.module, size, seed) };
  document.body.dataset.ready = 'true';
}

main().catch((e: unknown) => {
  showError(e instanceof Error ? e.message : String(e));
  document.body.dataset.ready = 'true';
});
