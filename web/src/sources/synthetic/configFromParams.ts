// A synthetic session's settings from URL parameters (the page, eval and tests share it):
//   synthetic=<panorama.hdr> seed duration width height roll exposure response noise
//   encoding poses=clean|realistic trajectory=procedural|look-around|ar-user|euroc camera=metadata|phone
import { RESPONSE_NAMES } from '../../common/cameraResponse';
import { clipText } from '../../common/untrustedText';
import { PANORAMA_NAME_PATTERN } from '../sessionSchema';
import { DEFAULT_SYNTHETIC, type ExposureMode, REALISTIC_POSES, type SyntheticConfig } from './plan';

export type TrajectoryKind = 'procedural' | 'look-around' | 'ar-user' | 'euroc';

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
  if (!PANORAMA_NAME_PATTERN.test(name)) throw new Error(`synthetic=${clipText(name, 80)} must name a fetched panorama, e.g. lebombo_1k.hdr`);
  const phone = oneOf(p.get('camera'), ['metadata', 'phone'] as const, 'metadata', 'camera') === 'phone';
  const config: SyntheticConfig = {
    ...DEFAULT_SYNTHETIC,
    panoramaName: name,
    seed: number(p.get('seed'), DEFAULT_SYNTHETIC.seed, 'seed', 0, 2 ** 31),
    durationSeconds: number(p.get('duration'), DEFAULT_SYNTHETIC.durationSeconds, 'duration', 0.1, 3600), // up to an hour: the soak
    width: number(p.get('width'), DEFAULT_SYNTHETIC.width, 'width', 16, 4096),
    height: number(p.get('height'), DEFAULT_SYNTHETIC.height, 'height', 16, 4096),
    rollDegrees: number(p.get('roll'), 0, 'roll', -180, 180),
    exposure: oneOf<ExposureMode>(p.get('exposure'), ['locked', 'bracketed', 'auto'], phone ? 'auto' : DEFAULT_SYNTHETIC.exposure, 'exposure'),
    response: oneOf(p.get('response'), RESPONSE_NAMES, DEFAULT_SYNTHETIC.response, 'response'),
    cameraMetadata: phone ? 'none' : 'full',
    noise: oneOf(p.get('noise'), ['0', '1'] as const, '1', 'noise') === '1',
    encoding: oneOf(p.get('encoding'), ['png', 'jpeg'] as const, DEFAULT_SYNTHETIC.encoding, 'encoding'),
    poseError: oneOf(p.get('poses'), ['clean', 'realistic'] as const, 'clean', 'poses') === 'realistic' ? REALISTIC_POSES : DEFAULT_SYNTHETIC.poseError,
  };
  if (config.cameraMetadata === 'none' && config.exposure !== 'auto') throw new Error(`camera=phone has auto exposure only (the page cannot set a phone's exposure in AR): drop exposure=${config.exposure}`);
  return { config, trajectory: oneOf<TrajectoryKind>(p.get('trajectory'), ['procedural', 'look-around', 'ar-user', 'euroc'], 'procedural', 'trajectory') };
}

