// Entry point of the lab (web/lab.html): a WebGL2 canvas, the wasm core and the building
// blocks (blocks.ts), published as window.lumicapLab for the end-to-end tests, `npm run
// eval` and `npm run bench`. Not part of the app: nothing here ships in its bundle.
import { loadBrowserCore } from '../core/browserCore';
import type { LumicapCoreModule } from '../core/lumicap_core';
import { probeGpu } from '../gpu/capabilities';
import { GpuContext } from '../gpu/gpuContext';
import * as blocks from './blocks';

export interface LumicapLab {
  gl: WebGL2RenderingContext;
  gpu: GpuContext;
  core: LumicapCoreModule;
  blocks: typeof blocks;
}

declare global {
  interface Window {
    lumicapLab?: LumicapLab;
  }
}

async function main(): Promise<void> {
  const canvas = document.getElementById('lab') as HTMLCanvasElement;
  const gl = canvas.getContext('webgl2', { antialias: false, premultipliedAlpha: false, preserveDrawingBuffer: true });
  const caps = probeGpu(gl);
  if (!gl || caps.missing.length > 0) throw new Error(`this browser lacks ${caps.missing.join(', ')}`);
  const core = await loadBrowserCore();
  window.lumicapLab = { gl, gpu: new GpuContext(gl), core: core.module, blocks };
  document.body.dataset.ready = 'true';
}

main().catch((e: unknown) => {
  document.body.dataset.error = e instanceof Error ? e.message : String(e);
  document.body.dataset.ready = 'true';
});
