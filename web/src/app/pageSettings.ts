// The page's controls and the settings kept on the device (settingsStore.ts): on load, a
// kept choice is applied unless the URL names it; every change is kept. Failures to read
// or keep are told, and the page goes on with the defaults.
import type { LightingMode } from '../render/sceneLighting';
import { type PageSettings, loadSettings, saveSettings } from './settingsStore';

interface Controls {
  lighting: HTMLSelectElement;
  split: HTMLInputElement;
  speed: HTMLSelectElement;
  exportFormat: HTMLSelectElement;
}

export async function keepPageSettings(params: URLSearchParams, c: Controls, say: (message: string) => void, apply: { lighting(v: LightingMode): void; split(on: boolean): void }): Promise<void> {
  let kept: PageSettings = {};
  try {
    kept = await loadSettings();
  } catch (e) {
    say((e as Error).message);
  }
  if (kept.lightingMode && !params.has('lighting')) {
    c.lighting.value = kept.lightingMode;
    apply.lighting(kept.lightingMode);
  }
  if (kept.splitView !== undefined && !params.has('split')) {
    c.split.checked = kept.splitView;
    apply.split(kept.splitView);
  }
  if (kept.speed && !params.has('speed')) c.speed.value = kept.speed;
  if (kept.exportFormat) c.exportFormat.value = kept.exportFormat;
  const current = (): PageSettings => ({
    lightingMode: c.lighting.value as LightingMode,
    splitView: c.split.checked,
    speed: c.speed.value as '1' | '2' | 'max',
    exportFormat: c.exportFormat.value as 'hdr' | 'exr' | 'ktx2',
  });
  const keep = () =>
    void saveSettings(current()).catch((e: Error) => say(`your settings could not be kept: ${e.message}`));
  for (const el of [c.lighting, c.split, c.speed, c.exportFormat]) el.addEventListener('change', keep);
}
