// Which source the page opens, from its URL:
//   ?session=<url>                 replay a recorded session
//   ?synthetic=<panorama.hdr>&...  render a synthetic session on the GPU
//                                  (seed, duration, exposure, trajectory, response, noise, encoding, roll)
//   (nothing)                      the bundled demo session
import { decodeWithBrowser } from './browserImageCodec';
import type { FrameSource } from './frameSource';
import { ReplaySource } from './replaySource';
import { syntheticConfigFromParams } from './synthetic/configFromParams';
import { SyntheticSource } from './synthetic/syntheticSource';

export const DEMO_SESSION_URL = 'data/sessions/demo.zip';

export async function sourceFromUrl(search: string, gl: WebGL2RenderingContext): Promise<FrameSource> {
  const p = new URLSearchParams(search);
  if (p.has('synthetic')) {
    const { config, trajectory } = syntheticConfigFromParams(p);
    return SyntheticSource.create(gl, config, trajectory);
  }
  return ReplaySource.fromUrl(p.get('session') ?? DEMO_SESSION_URL, decodeWithBrowser);
}
