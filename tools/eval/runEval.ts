// `npm run eval`'s driver, shared with its smoke test (e2e/eval-bench-smoke.spec.ts):
// runs each scene in the page (web/src/lab/evalScene.ts) and collects the results.
import type { Page } from '@playwright/test';
import type { EvalSceneSpec, EvalSettings, SceneResult } from '../../web/src/lab/evalScene';

// Each panorama with its own camera response curve (common/cameraResponse.ts), so the
// phone camera's self-calibration meets every curve.
const scenes: Array<Omit<EvalSceneSpec, 'id' | 'exposure'>> = [
  { panorama: 'lebombo_1k.hdr', kind: 'indoor', trajectory: 'euroc', seed: 11, response: 'lumicap-s-curve' },
  { panorama: 'st_fagans_interior_1k.hdr', kind: 'indoor', trajectory: 'procedural', seed: 12, response: 'lumicap-rgb-s-curves' },
  { panorama: 'kiara_1_dawn_1k.hdr', kind: 'outdoor', trajectory: 'procedural', seed: 13, response: 'lumicap-shoulder' },
  { panorama: 'venice_sunset_1k.hdr', kind: 'outdoor', trajectory: 'euroc', seed: 14, response: 'srgb' },
  // An AR user walking around the placed object and looking at it, glancing up and around
  // now and then (trajectory.ts arUserTrajectory): what the product's users do.
  { panorama: 'st_fagans_interior_1k.hdr', kind: 'indoor', trajectory: 'ar-user', seed: 15, response: 'lumicap-rgb-s-curves' },
  // A midday sun with 65% of the sphere's energy within 1 degree (clipped sources, #15).
  { panorama: 'rooitou_park_1k.hdr', kind: 'outdoor', trajectory: 'procedural', seed: 17, response: 'lumicap-s-curve' },
  { panorama: 'kiara_1_dawn_1k.hdr', kind: 'outdoor', trajectory: 'ar-user', seed: 16, response: 'lumicap-shoulder' },
];

/**
 * Five panoramas (two indoor, three outdoor, one of them a midday sun), each with
 * bracketed and auto exposure, and
 * an AR user's walk in one indoor and one outdoor panorama; the auto scenes also feed the
 * same frames, without exposure times or response, to the phone engines (the headline:
 * what a phone browser gives).
 */
export const EVAL_SCENES: EvalSceneSpec[] = [
  ...scenes.flatMap((s) => (['bracketed', 'auto'] as const).map((exposure) => ({ ...s, exposure, id: `${s.panorama.replace(/_1k\.hdr$/, '')}-${s.trajectory}-${exposure}` }))),
  // The drift correction's stress scene (#16): a tracker drifting 10 degrees per minute, the phone's camera.
  { panorama: 'st_fagans_interior_1k.hdr', kind: 'indoor', trajectory: 'ar-user', seed: 18, response: 'lumicap-rgb-s-curves', exposure: 'auto', driftDegreesPerMinute: 10, id: 'st_fagans_interior-ar-user-auto-drift10' },
];

/** The settings: 60 s at 10 frames/s, 640x480, face size 128. */
export const FULL_SETTINGS: EvalSettings = { durationSeconds: 60, fps: 10, width: 640, height: 480, faceSize: 128, renderSize: 96, thumbnails: true };

/** A tiny run that exercises every step, a build included (npm test). */
export const SMOKE_SETTINGS: EvalSettings = { durationSeconds: 10, fps: 10, width: 160, height: 120, faceSize: 32, renderSize: 32, thumbnails: true };
export const SMOKE_SCENES: EvalSceneSpec[] = [
  { id: 'smoke-kiara-look-around-bracketed', panorama: 'kiara_1_dawn_1k.hdr', kind: 'outdoor', trajectory: 'look-around', exposure: 'bracketed', response: 'lumicap-s-curve', seed: 3 },
  // The phone engines need auto exposure (they get the same frames without its metadata).
  { id: 'smoke-lebombo-look-around-auto', panorama: 'lebombo_1k.hdr', kind: 'indoor', trajectory: 'look-around', exposure: 'auto', response: 'lumicap-s-curve', seed: 4 },
];

export interface MachineInfo {
  os: string;
  cpu: string;
  cores: number;
  node: string;
  browser: string;
  glRenderer: string;
}

export async function machineInfo(page: Page): Promise<MachineInfo> {
  const os = await import('node:os');
  const browser = page.context().browser()?.version() ?? 'unknown';
  const glRenderer = await page.evaluate(() => {
    const gl = window.lumicapLab!.gl;
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return String(ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  });
  return { os: `${os.type()} ${os.release()}`, cpu: os.cpus()[0]?.model ?? 'unknown', cores: os.cpus().length, node: process.version, browser: `Chromium ${browser}`, glRenderer };
}

export async function runScene(page: Page, spec: EvalSceneSpec, settings: EvalSettings): Promise<SceneResult> {
  return page.evaluate(
    ({ spec, settings }) => {
      const lab = window.lumicapLab!;
      return lab.blocks.runEvalScene(lab.gpu, lab.core, spec, settings, (s: string) => console.log(`[eval] ${s}`));
    },
    { spec, settings },
  );
}

export async function runEval(page: Page, specs: EvalSceneSpec[], settings: EvalSettings, log: (s: string) => void = console.log): Promise<SceneResult[]> {
  const onConsole = (m: { text(): string }) => {
    if (m.text().startsWith('[eval]')) log(m.text().slice(7));
  };
  page.on('console', onConsole);
  const results: SceneResult[] = [];
  try {
    for (const spec of specs) {
      log(`scene ${spec.id} (${spec.kind}, ${spec.trajectory}, ${spec.exposure}, seed ${spec.seed}) ...`);
      const r = await runScene(page, spec, settings);
      log(`scene ${spec.id}: ${r.frames} frames, ${r.keptImages} kept, ${r.probesBuilt} probe(s) built, ${r.wallSeconds.toFixed(0)} s`);
      results.push(r);
    }
  } finally {
    page.off('console', onConsole);
  }
  return results;
}
