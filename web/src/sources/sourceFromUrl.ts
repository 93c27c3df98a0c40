// Which source the page opens, from its URL:
//   ?session=<url>                 replay a recorded session
//   ?synthetic=<panorama.hdr>&...  render a synthetic session on the GPU
//                                  (seed, duration, exposure, trajectory, response, noise, encoding, roll)
//   (nothing)                      the bundled demo session
import { decodeWithBrowser } from './browserImageCodec';
import type { FrameSource } from './frameSource';
import { ReplaySource } from './replaySource';
import { DEFAULT_SYNTHETIC, type ExposureMode, REALISTIC_POSES, type SyntheticConfig } from './synthetic/plan';
import { SyntheticSource, type TrajectoryKind } from './synthetic/syntheticSource';

export const DEMO_SESSION_URL = 'data/sessions/demo.zip';

function oneOf<T extends string>(value: string | null, allowed: readonly T[], fallback: T, name: string): T {
  if (value === null) return fallback;
  if ((allowed as readonly string[]).includes(value)) return value as T;
  throw new Error(`URL parameter ${name}=${value} must be one of ${allowed.join(', ')}`);
}

function number(value: string | null, fallback: number, name: string, lo: number, hi: number): number {
  if (value === null) return fallback;
  const n = Number(value);
  if (!Number.isFinite(n) || n < lo || n > hi) throw new Error(`URL parameter ${name}=${value} must be a number in ${lo}..${hi}`);
  return n;
}

export function syntheticConfigFromParams(p: URLSearchParams): { config: SyntheticConfig; trajectory: TrajectoryKind } {
  const name = p.get('synthetic')!;
  if (!/^[\w.-]+\.hdr$/.test(name)) throw new Error(`synthetic=${name} must name a fetched panorama, e.g. lebombo_1k.hdr`);
  const config: SyntheticConfig = {
    ...DEFAULT_SYNTHETIC,
    panoramaName: name,
    seed: number(p.get('seed'), DEFAULT_SYNTHETIC.seed, 'seed', 0, 2 ** 31),
    durationSeconds: number(p.get('duration'), DEFAULT_SYNTHETIC.durationSeconds, 'duration', 0.1, 600),
    width: number(p.get('width'), DEFAULT_SYNTHETIC.width, 'width', 16, 4096),
    height: number(p.get('height'), DEFAULT_SYNTHETIC.height, 'height', 16, 4096),
    rollDegrees: number(p.get('roll'), 0, 'roll', -180, 180),
    exposure: oneOf<ExposureMode>(p.get('exposure'), ['locked', 'bracketed', 'auto'], DEFAULT_SYNTHETIC.exposure, 'exposure'),
    response: oneOf(p.get('response'), ['srgb', 'lumicap-s-curve'] as const, DEFAULT_SYNTHETIC.response, 'response'),
    noise: oneOf(p.get('noise'), ['0', '1'] as const, '1', 'noise') === '1',
    encoding: oneOf(p.get('encoding'), ['png', 'jpeg'] as const, DEFAULT_SYNTHETIC.encoding, 'encoding'),
    poseError: oneOf(p.get('poses'), ['clean', 'realistic'] as const, 'clean', 'poses') === 'realistic' ? REALISTIC_POSES : DEFAULT_SYNTHETIC.poseError,
  };
  return { config, trajectory: oneOf<TrajectoryKind>(p.get('trajectory'), ['procedural', 'euroc'], 'procedural', 'trajectory') };
}

export async function sourceFromUrl(search: string, gl: WebGL2RenderingContext): Promise<FrameSource> {
  const p = new URLSearchParams(search);
  if (p.has('synthetic')) {
    const { config, trajectory } = syntheticConfigFromParams(p);
    return SyntheticSource.create(gl, config, trajectory);
  }
  return ReplaySource.fromUrl(p.get('session') ?? DEMO_SESSION_URL, decodeWithBrowser);
}
