// Which source the page opens, from its URL:
//   ?session=<url>                 replay a recorded session
//   ?synthetic=<panorama.hdr>&...  render a synthetic session on the GPU
//                                  (seed, duration, exposure, trajectory, response, noise, encoding, roll)
//   (nothing)                      the bundled demo session (the app loops it)
import type { GpuContext } from '../gpu/gpuContext';
import { decodeWithBrowser } from './browserImageCodec';
import type { FrameSource } from './frameSource';
import { ReplaySource } from './replaySource';
import { syntheticConfigFromParams } from './synthetic/configFromParams';
import { SyntheticSource } from './synthetic/syntheticSource';

export const DEMO_SESSION_URL = 'data/sessions/demo.zip';

/** The URL opens the bundled demo session (neither a session nor a synthetic one named). */
export function isBundledDemo(search: string): boolean {
  const p = new URLSearchParams(search);
  return !p.has('synthetic') && !p.has('session');
}

export async function sourceFromUrl(search: string, gpu: GpuContext): Promise<FrameSource> {
  const p = new URLSearchParams(search);
  if (p.has('synthetic')) {
    const { config, trajectory } = syntheticConfigFromParams(p);
    return SyntheticSource.create(gpu, config, trajectory);
  }
  return ReplaySource.fromUrl(p.get('session') ?? DEMO_SESSION_URL, decodeWithBrowser);
}
