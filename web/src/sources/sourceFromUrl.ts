// Which source the page opens, from its URL:
//   ?session=<url>                 replay a recorded session (same origin only)
//   ?synthetic=<panorama.hdr>&...  render a synthetic session on the GPU
//                                  (seed, duration, exposure, trajectory, response, noise, encoding, roll)
//   (nothing)                      the bundled demo session (the app loops it)
//   ?session=<url>&camera=phone    the recording without its exposure times and response (phoneCamera.ts)
import { sameOriginUrl } from '../common/sameOrigin';
import type { GpuContext } from '../gpu/gpuContext';
import { decodeWithBrowser } from './browserImageCodec';
import type { FrameSource } from './frameSource';
import { asPhoneCamera } from './phoneCamera';
import { ReplaySource } from './replaySource';
import { SessionError } from './sessionErrors';
import { syntheticConfigFromParams } from './synthetic/configFromParams';
import { SyntheticSource } from './synthetic/syntheticSource';

export const DEMO_SESSION_URL = 'data/sessions/demo.zip';

/** The URL opens the bundled demo session (neither a session nor a synthetic one named). */
export function isBundledDemo(search: string): boolean {
  const p = new URLSearchParams(search);
  return !p.has('synthetic') && !p.has('session');
}

export async function sourceFromUrl(search: string, gpu: GpuContext, pageUrl: string = location.href): Promise<FrameSource> {
  const p = new URLSearchParams(search);
  if (p.has('synthetic')) {
    const { config, trajectory } = syntheticConfigFromParams(p);
    return SyntheticSource.create(gpu, config, trajectory);
  }
  // A session link may only point at this page's origin (a file the user picks is read directly).
  const raw = p.get('session') ?? DEMO_SESSION_URL;
  let url: string;
  try {
    url = sameOriginUrl(raw, pageUrl).href;
  } catch (e) {
    throw new SessionError('off-origin', `session=${(e as Error).message}`);
  }
  const replay = await ReplaySource.fromUrl(url, decodeWithBrowser);
  // A synthetic session renders its phone camera itself; a recorded one drops what a phone would not give.
  return p.get('camera') === 'phone' ? asPhoneCamera(replay) : replay;
}
