// The user's choices in the page kept on this device (localStore.ts, store 'settings'):
// the object's lighting, the split view, playback speed, the export format.
// A URL parameter still wins over a kept choice. Version SETTINGS_RECORD_VERSION; an
// unknown version is refused with a message (the defaults apply), unknown fields dropped.
import { z } from 'zod';
import { getRecord, putRecord } from './localStore';

export const SETTINGS_RECORD_VERSION = 1;
const KEY = 'page';

const SettingsSchema = z.object({
  lightingMode: z.enum(['captured', 'static', 'platform']).optional(),
  splitView: z.boolean().optional(),
  speed: z.enum(['1', '2', 'max']).optional(),
  exportFormat: z.enum(['hdr', 'exr', 'ktx2']).optional(),
});

export type PageSettings = z.infer<typeof SettingsSchema>;

/** The kept settings ({} when none); throws with a message on a record this app cannot read. */
export async function loadSettings(): Promise<PageSettings> {
  const r = await getRecord<{ key: string; version: number; settings: unknown }>('settings', KEY);
  if (!r) return {};
  if (r.version !== SETTINGS_RECORD_VERSION) throw new Error(`the kept settings have record version ${r.version}, this app reads ${SETTINGS_RECORD_VERSION}: the defaults apply`);
  const parsed = SettingsSchema.safeParse(r.settings);
  if (!parsed.success) throw new Error(`the kept settings are not readable (${parsed.error.issues[0]?.message ?? 'invalid'}): the defaults apply`);
  return parsed.data;
}

export async function saveSettings(s: PageSettings): Promise<void> {
  await putRecord('settings', { key: KEY, version: SETTINGS_RECORD_VERSION, settings: SettingsSchema.parse(s) });
}
