// Entry point of the app (web/index.html): builds the page's parts, opens the source the
// URL names (the bundled demo session by default) and publishes the automation API
// (window.lumicap, automation.ts). Data flow lives in AppController. The eval, bench and
// test harness is a separate entry (web/lab.html): none of it is in this bundle.
import buildSizes from '../../generated/build-info.json';
import { loadBrowserCore } from '../core/browserCore';
import type { LoadedCore } from '../core/coreModule';
import { runEccSelfCheck, type SelfCheckResult } from '../core/selfCheck';
import { type GpuCapabilities, probeGpu } from '../gpu/capabilities';
import { decodeWithBrowser } from '../sources/browserImageCodec';
import { recordSession } from '../sources/recorder';
import { ReplaySource } from '../sources/replaySource';
import { MemorySink } from '../sources/sessionWriter';
import { isBundledDemo, sourceFromUrl } from '../sources/sourceFromUrl';
import { SyntheticSource } from '../sources/synthetic/syntheticSource';
import { fillDefinitionList } from '../ui/definitionList';
import { showCapture, showFrame } from '../ui/panels';
import { downloadBytes } from '../ui/download';
import { forgetEverything } from './localStore';
import { keepPageSettings } from './pageSettings';
import { bindPlayerControls } from '../ui/playerControls';
import { modelFromFiles } from './modelFiles';
import { AppController, type AppView } from './appController';
import { type LumicapPageApi, automationApi } from './automation';
import { setUpLiveAr } from './liveArUi';

declare global {
  interface Window {
    lumicap?: LumicapPageApi;
  }
}

function byId<T extends HTMLElement = HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`page is missing #${id}`);
  return el as T;
}

function showError(text: string): void {
  if (text === '') return clearError(); // the problem is over (a restored GPU context)
  const p = byId('message');
  p.textContent = text;
  p.hidden = false;
  document.body.dataset.error = text;
}

function clearError(): void {
  byId('message').hidden = true;
  delete document.body.dataset.error;
}

const mb = (bytes: number) => `${(bytes / 1e6).toFixed(2)} MB`;

function showBuildInfo(core: LoadedCore, gpu: GpuCapabilities): SelfCheckResult {
  fillDefinitionList(byId('gpu-info'), [
    ['WebGL2', gpu.webgl2 ? 'yes' : 'no', gpu.webgl2 ? 'good' : 'bad'],
    ...Object.entries(gpu.extensions).map(([n, ok]): [string, string, 'good' | 'bad'] => [n, ok ? 'yes' : 'no', ok ? 'good' : 'bad']),
    ['renderer', gpu.renderer],
    ['max cube face', `${gpu.maxCubeMapSize} px`],
  ]);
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
  return check;
}

async function main(): Promise<void> {
  const canvas = byId<HTMLCanvasElement>('view');
  const gl = canvas.getContext('webgl2', { antialias: false, premultipliedAlpha: false, preserveDrawingBuffer: true });
  const gpu = probeGpu(gl);
  const core = await loadBrowserCore();
  const check = showBuildInfo(core, gpu);
  const diagnostics = { gpu, selfCheck: check, runSelfCheck: (size: number, seed: number) => runEccSelfCheck(core.module, size, seed), enums: core.module.enumValues() };
  if (!gl || gpu.missing.length > 0) {
    showError(`This browser lacks ${gpu.missing.join(', ')}: lumicap needs WebGL2 with float render targets.`);
    document.body.dataset.ready = 'true';
    return;
  }

  const play = byId<HTMLButtonElement>('play');
  const seek = byId<HTMLInputElement>('seek');
  const save = byId<HTMLButtonElement>('save-session');
  const view: AppView = {
    frame(frame, count) {
      showFrame(byId('frame-info'), frame, count);
      seek.value = String(frame.index);
    },
    capture(session, decision, hint) {
      showCapture(byId('capture-info'), session, decision, hint);
    },
    source(source, player) {
      byId('source-label').textContent = `${source.label}: ${source.frameCount} frames`;
      seek.max = String(Math.max(source.frameCount - 1, 0));
      byId<HTMLInputElement>('loop').checked = player.loop;
      save.hidden = !(source instanceof SyntheticSource);
      delete document.body.dataset.playback;
    },
    playing(isPlaying, ended) {
      play.textContent = isPlaying ? 'Pause' : 'Play';
      if (ended) document.body.dataset.playback = 'ended';
    },
    looped() {
      document.body.dataset.playback = 'looped';
    },
    error: showError,
    lighting(description) {
      byId('lighting-info').textContent = description;
    },
    calibration(state) {
      byId('calibration-info').textContent = state.message;
      document.body.dataset.calibration = state.origin;
    },
    storage(message) {
      byId('storage-info').textContent = message;
    },
  };
  const params = new URLSearchParams(location.search);
  // The bundled demo loops (the object stays on show, lit by what the first pass captured);
  // ?loop=1 loops any session, ?loop=0 plays the demo once.
  const loopParam = params.get('loop');
  if (loopParam !== null && loopParam !== '0' && loopParam !== '1') showError(`URL parameter loop=${loopParam} must be 0 or 1`);
  const loopUrlSource = loopParam === '1' || (loopParam !== '0' && isBundledDemo(location.search));
  const captureParam = params.get('capture') ?? 'hdr';
  if (!['hdr', 'sdr', 'off'].includes(captureParam)) showError(`URL parameter capture=${captureParam} must be hdr, sdr or off; using hdr`);
  const mode = captureParam === 'sdr' ? 'sdr' : 'hdr';
  const faceSize = Number(params.get('face') ?? 128);
  // Exposure and response of sources that give none (a phone): from the pixels, or t = 1 and sRGB.
  const radiometryParam = params.get('radiometry') ?? 'pixels';
  if (radiometryParam !== 'pixels' && radiometryParam !== 'none') showError(`URL parameter radiometry=${radiometryParam} must be pixels or none; using pixels`);
  const radiometry = radiometryParam === 'none' ? 'none' : 'pixels';
  // A session as a phone's camera gives it (no exposure times, no response) or with its metadata: sourceFromUrl applies it.
  const cameraParam = params.get('camera');
  if (cameraParam !== null && cameraParam !== 'phone' && cameraParam !== 'metadata') showError(`URL parameter camera=${cameraParam} must be phone (no exposure times, no response) or metadata; using metadata`);
  // Where the radiometry solves run: the core's worker (default) or the main thread (the first version, for comparison).
  const solvesParam = params.get('solves') ?? 'worker';
  if (solvesParam !== 'worker' && solvesParam !== 'main') showError(`URL parameter solves=${solvesParam} must be worker or main; using worker`);
  const radiometryThread = solvesParam === 'main' ? 'main' : 'worker';
  // How built maps are copied to the CPU: async (default) or sync (the first version, the bench's comparison).
  const readbackParam = params.get('readback') ?? 'async';
  if (readbackParam !== 'async' && readbackParam !== 'sync') showError(`URL parameter readback=${readbackParam} must be async or sync; using async`);
  const cpuCopyReadback = readbackParam === 'sync' ? 'sync' : 'async';
  // What a build's extraction reads back: fenced and collected once the GPU has passed the fence (default), or read on its frame (the first version).
  const extractionParam = params.get('extraction') ?? 'deferred';
  if (extractionParam !== 'deferred' && extractionParam !== 'sync') showError(`URL parameter extraction=${extractionParam} must be deferred or sync; using deferred`);
  const extractionReadback = extractionParam === 'sync' ? 'sync' : 'deferred';
  // Clipped suns and lamps: estimated from their surround (default) or left at the clip level.
  const sourcesParam = params.get('sources') ?? 'estimate';
  if (sourcesParam !== 'estimate' && sourcesParam !== 'off') showError(`URL parameter sources=${sourcesParam} must be estimate or off; using estimate`);
  const clippedSources = sourcesParam === 'off' ? 'off' : 'estimate';
  // Pose drift: each kept image registered to its probe's map in a worker (default), or the tracker's poses as they come.
  const driftParam = params.get('drift') ?? 'on';
  if (driftParam !== 'on' && driftParam !== 'off') showError(`URL parameter drift=${driftParam} must be on or off; using on`);
  const driftCorrection = driftParam !== 'off';
  const driftModelParam = params.get('driftModel') ?? 'graph';
  if (driftModelParam !== 'graph' && driftModelParam !== 'independent') showError(`URL parameter driftModel=${driftModelParam} must be graph or independent; using graph`);
  const driftModel = driftModelParam === 'independent' ? 'independent' : 'graph';
  // Live AR's light estimate in the capture: its reflection cube as the holes' prior and its main light where the camera has not looked (default), its SH as the prior only (the first version), or neither.
  const platformParam = params.get('platform') ?? 'reflection';
  if (platformParam !== 'reflection' && platformParam !== 'sh' && platformParam !== 'off') showError(`URL parameter platform=${platformParam} must be reflection, sh or off; using reflection`);
  const platformEstimate = platformParam === 'sh' || platformParam === 'off' ? platformParam : 'reflection';
  // GPU memory for kept images and maps (MB): least recently used probes give theirs up first.
  const budgetParam = params.get('budget');
  const budgetMb = budgetParam === null ? NaN : Number(budgetParam);
  if (budgetParam !== null && !(budgetMb >= 8 && budgetMb <= 4096)) showError(`URL parameter budget=${budgetParam} must be a number of MB in 8..4096; using the default`);
  const memoryBudget = budgetMb >= 8 && budgetMb <= 4096 ? { memoryBudgetBytes: budgetMb * 2 ** 20 } : {};
  // The object's shadow on the floor, from the light it is lit by (default), or none.
  const shadowParam = params.get('shadow') ?? 'on';
  if (shadowParam !== 'on' && shadowParam !== 'off') showError(`URL parameter shadow=${shadowParam} must be on or off; using on`);
  // A replayed session's probes kept for the next visit (default), or not (?keep=0).
  const keepParam = params.get('keep') ?? '1';
  if (keepParam !== '0' && keepParam !== '1') showError(`URL parameter keep=${keepParam} must be 0 or 1; keeping`);
  const app = new AppController(gl, core.module, view, { capture: { mode, faceSize: Number.isFinite(faceSize) ? faceSize : 128, radiometry, radiometryThread, cpuCopyReadback, extractionReadback, clippedSources, driftCorrection, driftModel, platformEstimate, ...memoryBudget }, captureEnabled: captureParam !== 'off', groundShadow: shadowParam !== 'off', keepCaptures: keepParam !== '0' });
  const models: Record<string, string> = {
    lantern: 'data/models/Lantern/glTF/Lantern.gltf',
    waterbottle: 'data/models/KhronosSampleModels/SpecGlossVsMetalRough/glTF/SpecGlossVsMetalRough.gltf',
    duck: 'data/models/KhronosSampleModels/Duck/glTF_Binary/Duck.glb',
  };
  // The object: its name and the loader's warnings (what it drew differently or left out).
  const showModel = () => {
    const info = app.modelInfo;
    byId('model-status').textContent = info ? `${info.name}${info.warnings.length ? ` (${info.warnings.length} warning${info.warnings.length > 1 ? 's' : ''})` : ''}` : 'no object';
    const list = byId('model-warnings');
    list.replaceChildren(...(info?.warnings ?? []).map((w) => Object.assign(document.createElement('li'), { textContent: w })));
    list.hidden = !info?.warnings.length;
    const animation = byId<HTMLButtonElement>('model-animation');
    animation.hidden = !info?.animation;
    if (info?.animation) animation.textContent = `${info.animation.playing ? 'Pause' : 'Play'} animation “${info.animation.clip}”`;
  };
  byId('model-animation').addEventListener('click', () => {
    app.setAnimationPlaying(!app.modelInfo?.animation?.playing);
    showModel();
  });
  const loadModel = async (load: () => Promise<unknown>) => {
    try {
      await load();
    } catch (e) {
      showError(`the object could not be loaded: ${(e as Error).message}`);
    }
    showModel();
  };
  const modelName = params.get('model') ?? 'lantern';
  if (modelName !== 'none') await loadModel(() => app.loadModel(models[modelName] ?? modelName));
  else showModel();
  const modelFile = byId<HTMLInputElement>('model-file');
  modelFile.addEventListener('change', () => {
    const files = [...(modelFile.files ?? [])];
    modelFile.value = '';
    clearError();
    void loadModel(async () => {
      const m = modelFromFiles(files);
      await app.loadModel(m.url, m.fetcher, m.pageUrl);
    });
  });
  const anchorParam = params.get('anchor')?.split(',').map(Number);
  if (anchorParam?.length === 3 && anchorParam.every(Number.isFinite)) app.setAnchor(anchorParam as [number, number, number]);
  const diffuse = params.get('diffuse');
  if (diffuse === 'sh9' || diffuse === 'cube') app.setDiffuse(diffuse === 'sh9' ? 'sh9' : 'irradiance-cube');
  else if (diffuse !== null) showError(`URL parameter diffuse=${diffuse} must be cube or sh9; using cube`);
  const split = byId<HTMLInputElement>('split-view');
  split.checked = params.get('split') === '1';
  app.setSplitView(split.checked);
  split.addEventListener('change', () => app.setSplitView(split.checked));
  const lightingSelect = byId<HTMLSelectElement>('lighting-mode');
  lightingSelect.addEventListener('change', () => app.setLightingMode(lightingSelect.value === 'static' || lightingSelect.value === 'platform' ? lightingSelect.value : 'captured'));
  const modeSelect = byId<HTMLSelectElement>('capture-mode');
  modeSelect.value = app.settings.captureEnabled ? mode : 'off';
  modeSelect.addEventListener('change', () => {
    // Off keeps what was captured; another method re-opens the session from the start.
    app.setCaptureEnabled(modeSelect.value !== 'off');
    if (modeSelect.value !== 'off') app.setCaptureMode(modeSelect.value === 'sdr' ? 'sdr' : 'hdr', selectedSpeed());
  });
  // After live AR, the page returns to the demo (or the session in the URL).
  const live = setUpLiveAr(app, () => void sourceFromUrl(location.search, app.gpuContext).then((s) => app.open(s, { speed: selectedSpeed(), loop: loopUrlSource })).catch((e: Error) => showError(e.message)));
  window.lumicap = automationApi(app, { ...diagnostics, wasmHeapBytes: () => core.module.HEAPU8.length, openCvCalls: () => core.module.openCvEntryCount() }, live);

  const speedSelect = byId<HTMLSelectElement>('speed');
  const selectedSpeed = () => (speedSelect.value === 'max' ? 'max' : Number(speedSelect.value)) as 'max' | number;
  const openFile = async (file: File) => {
    clearError();
    try {
      await app.open(await ReplaySource.fromFile(file, decodeWithBrowser), { speed: selectedSpeed(), restoreKept: true });
    } catch (e) {
      showError((e as Error).message);
    }
  };
  bindPlayerControls(
    { play, seek, speed: speedSelect, loop: byId<HTMLInputElement>('loop'), file: byId<HTMLInputElement>('session-file'), dropHint: byId('drop-hint') },
    () => app.currentPlayer,
    (f) => void openFile(f),
  );
  save.addEventListener('click', async () => {
    const source = app.currentPlayer?.source;
    if (!source) return;
    save.disabled = true;
    try {
      const sink = new MemorySink();
      await recordSession(source, sink, (done, total) => (save.textContent = `Saving ${done}/${total}…`));
      downloadBytes('lumicap-session.zip', sink.bytes(), 'application/zip');
    } catch (e) {
      showError(`saving the session failed: ${(e as Error).message}`);
    } finally {
      save.disabled = false;
      save.textContent = 'Save as session';
    }
  });

  // Exports: the object's probe in one format, or every probe in every format.
  const exportFormat = byId<HTMLSelectElement>('export-format');
  const exportWith = (button: HTMLButtonElement, what: () => 'zip' | 'hdr' | 'exr' | 'ktx2') =>
    button.addEventListener('click', async () => {
      button.disabled = true;
      try {
        const { name, bytes } = await app.exportLighting(what());
        downloadBytes(name, bytes);
      } catch (e) {
        showError(`export failed: ${(e as Error).message}`);
      } finally {
        button.disabled = false;
      }
    });
  exportWith(byId<HTMLButtonElement>('export-probe'), () => (exportFormat.value === 'exr' || exportFormat.value === 'ktx2' ? exportFormat.value : 'hdr'));
  exportWith(byId<HTMLButtonElement>('export-all'), () => 'zip');

  const speedParam = params.get('speed');
  if (speedParam === 'max' || speedParam === '2') speedSelect.value = speedParam;
  await keepPageSettings(params, { lighting: lightingSelect, split, speed: speedSelect, exportFormat }, (m) => view.storage?.(m), {
    lighting: (v) => app.setLightingMode(v),
    split: (on) => app.setSplitView(on),
  });
  // Leaving or hiding the page: keep the newest probes now (IndexedDB usually finishes the write).
  addEventListener('pagehide', () => app.flushKeep());
  document.addEventListener('visibilitychange', () => document.visibilityState === 'hidden' && app.flushKeep());
  byId<HTMLButtonElement>('forget-stored').addEventListener('click', async () => {
    try {
      await forgetEverything();
      view.storage?.('everything lumicap kept on this device is deleted (calibration, settings, probes); this page keeps running with what it has');
    } catch (e) {
      view.storage?.(`could not delete what is stored: ${(e as Error).message}`);
    }
  });
  try {
    await app.open(await sourceFromUrl(location.search, app.gpuContext), { autoplay: params.get('autoplay') !== '0', speed: selectedSpeed(), loop: loopUrlSource, restoreKept: true });
  } catch (e) {
    showError((e as Error).message);
  }
  document.body.dataset.ready = 'true';
}

main().catch((e: unknown) => {
  showError(e instanceof Error ? e.message : String(e));
  document.body.dataset.ready = 'true';
});
