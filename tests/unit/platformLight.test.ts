// The platform's light estimate brought into the capture (live AR): SH9 rotated from the
// light probe's space into the capture's, the main light's direction likewise, and where
// the main light goes in a probe's map (capture/platformMainLight.ts), against brute
// force: the SH evaluated at rotated directions, the disc's energy summed texel by texel.
import { describe, expect, it } from 'vitest';
import { texelDirection, texelSolidAngle } from '../../web/src/common/cubeMath';
import { rotateSh9, sh9Basis } from '../../web/src/common/sh9';
import { SplitMix64 } from '../../web/src/common/rng';
import { type Vec3, dot, normalize } from '../../web/src/common/vec';
import { MAX_LIGHT_TEXEL_RADIANCE, type PlatformMainLight, placePlatformMainLight } from '../../web/src/capture/platformMainLight';
import { XrLightEstimation, mainLightOf } from '../../web/src/sources/live/xrLightEstimation';

/** Column-major 3 x 3 rotation about a unit axis by `deg`. */
function rotation(axis: Vec3, deg: number): Float32Array {
  const [x, y, z] = normalize(axis);
  const a = (deg * Math.PI) / 180;
  const c = Math.cos(a);
  const s = Math.sin(a);
  const t = 1 - c;
  // Rows of R, then stored column-major.
  const r = [
    [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
    [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
    [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
  ];
  return Float32Array.of(r[0]![0]!, r[1]![0]!, r[2]![0]!, r[0]![1]!, r[1]![1]!, r[2]![1]!, r[0]![2]!, r[1]![2]!, r[2]![2]!);
}
const apply = (m: ArrayLike<number>, d: readonly number[]) => [0, 1, 2].map((r) => m[r]! * d[0]! + m[3 + r]! * d[1]! + m[6 + r]! * d[2]!);
const shAt = (sh: ArrayLike<number>, d: readonly number[], c: number) => sh9Basis(d).reduce((s, y, k) => s + sh[k * 3 + c]! * y, 0);

describe('SH9 rotation into the capture space', () => {
  it('L_C(d) equals L_P(R d) at random directions (float32 coefficients: 1e-5 of the field)', () => {
    const r64 = new SplitMix64(7);
    const rng = () => r64.uniform();
    for (let trial = 0; trial < 5; trial++) {
      const sh = Float32Array.from({ length: 27 }, () => rng() * 2 - 1);
      const R = rotation([rng() - 0.5, rng() - 0.5, rng() - 0.5], 10 + 300 * rng());
      const rotated = rotateSh9(sh, R);
      let worst = 0;
      for (let k = 0; k < 200; k++) {
        const d = normalize([rng() - 0.5, rng() - 0.5, rng() - 0.5]);
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(shAt(rotated, d, c) - shAt(sh, apply(R, d), c)));
      }
      expect(worst).toBeLessThan(1e-5 * 9);
    }
  });

  it('the identity leaves the coefficients as they are, and a wrong rotation is caught (it can fail)', () => {
    const sh = Float32Array.from({ length: 27 }, (_, i) => Math.sin(i + 1));
    const same = rotateSh9(sh, rotation([0, 1, 0], 0));
    sh.forEach((v, i) => expect(Math.abs(same[i]! - v)).toBeLessThan(1e-6));
    const turned = rotateSh9(sh, rotation([0, 1, 0], 90));
    expect(Math.max(...Array.from(turned, (v, i) => Math.abs(v - sh[i]!)))).toBeGreaterThan(0.1);
  });
});

describe("the platform's main light in the capture space", () => {
  const point = (x: number, y: number, z: number) => ({ x, y, z, w: 0 }) as DOMPointReadOnly;
  it('its direction is rotated probe -> capture (the transpose of probeFromCapture)', () => {
    const P = rotation([0, 1, 0], 30); // probe from capture
    const toLightProbe = normalize([0.3, 0.8, -0.5]);
    const l = mainLightOf({ sphericalHarmonicsCoefficients: new Float32Array(27), primaryLightDirection: point(...(toLightProbe as [number, number, number])), primaryLightIntensity: point(2, 3, 4) }, P)!;
    // Taken back into the probe's space it is the platform's direction.
    apply(P, l.directionToLight).forEach((v, i) => expect(Math.abs(v - toLightProbe[i]!)).toBeLessThan(1e-6));
    expect(l.intensity).toEqual([2, 3, 4]);
  });
  it('intensity 0 (no estimate) or a NaN gives no light', () => {
    const I = rotation([0, 1, 0], 0);
    expect(mainLightOf({ sphericalHarmonicsCoefficients: new Float32Array(27), primaryLightDirection: point(0, 1, 0), primaryLightIntensity: point(0, 0, 0) }, I)).toBeNull();
    expect(mainLightOf({ sphericalHarmonicsCoefficients: new Float32Array(27), primaryLightDirection: point(NaN, 1, 0), primaryLightIntensity: point(1, 1, 1) }, I)).toBeNull();
  });
});

describe("where the platform's main light goes in a probe's map", () => {
  const N = 32;
  const BASE: Vec3 = [0.2, 0.3, 0.4];
  /** A map of constant radiance; coverage 1 except in a cap of `holeDeg` around `hole`. */
  function map(hole: Vec3, holeDeg: number): Float32Array[] {
    return Array.from({ length: 6 }, (_, f) => {
      const face = new Float32Array(N * N * 4);
      for (let j = 0; j < N; j++) for (let i = 0; i < N; i++) {
        const t = (j * N + i) * 4;
        face.set([...BASE, dot(texelDirection(f, i, j, N), hole) > Math.cos((holeDeg * Math.PI) / 180) ? 0 : 1], t);
      }
      return face;
    });
  }
  const UP = normalize([0.2, 1, 0.1]);
  const K: Vec3 = [2, 1.5, 0.5];
  const light = (intensity: Vec3): PlatformMainLight => ({ directionToLight: UP, intensity });

  /** Energy the patch adds (sum over its texels of (new - old) x solid angle) and its centroid direction. */
  function added(o: ReturnType<typeof placePlatformMainLight>) {
    if (o.kind !== 'added') throw new Error(`expected 'added', got ${o.kind}`);
    const e = [0, 0, 0];
    const centroid = [0, 0, 0];
    o.texels.forEach((k, q) => {
      const f = Math.floor(k / (N * N));
      const t = k % (N * N);
      const i = t % N;
      const j = Math.floor(t / N);
      const w = texelSolidAngle(i, j, N);
      for (let c = 0; c < 3; c++) e[c]! += (o.rgb[q * 3 + c]! - BASE[c]!) * w;
      const d = texelDirection(f, i, j, N);
      for (let c = 0; c < 3; c++) centroid[c]! += d[c]! * w;
    });
    return { e, centroid: normalize(centroid) };
  }

  it('unseen: a disc whose energy is k x I exactly (float32 texels: 1e-6), centred on the direction (within a texel)', () => {
    const o = placePlatformMainLight(map(UP, 20), N, light([3, 2, 1]), K, []);
    const { e, centroid } = added(o);
    [6, 3, 0.5].forEach((E, c) => expect(Math.abs(e[c]! / E - 1)).toBeLessThan(1e-6));
    expect((Math.acos(Math.min(1, dot(centroid, UP))) * 180) / Math.PI).toBeLessThan(90 / N); // half a texel at the face centre is 45/N degrees
  });

  it('a light too bright for half floats is spread over the fewest texels that hold it, energy kept', () => {
    const o = placePlatformMainLight(map(UP, 20), N, light([300, 200, 100]), K, []);
    const { e } = added(o);
    expect(o.kind === 'added' && o.texels.length).toBeGreaterThan(1);
    if (o.kind !== 'added') return;
    expect(Math.max(...o.rgb)).toBeLessThanOrEqual(MAX_LIGHT_TEXEL_RADIANCE + 1);
    [600, 300, 50].forEach((E, c) => expect(Math.abs(e[c]! / E - 1)).toBeLessThan(1e-6));
  });

  it('seen: where the camera looked the data stands (nothing written)', () => {
    const o = placePlatformMainLight(map([0, -1, 0], 20), N, light([3, 2, 1]), K, []);
    expect(o).toEqual({ kind: 'seen', coverage: 1 });
  });

  it("the capture's own source estimate near the direction stands, and the angle between is reported", () => {
    const near = normalize([UP[0] + 0.1, UP[1], UP[2]]);
    const o = placePlatformMainLight(map(UP, 20), N, light([3, 2, 1]), K, [[1, 0, 0], near]);
    expect(o.kind).toBe('measured');
    if (o.kind === 'measured') expect(Math.abs(o.angleDeg - (Math.acos(dot(near, UP)) * 180) / Math.PI)).toBeLessThan(1e-9);
    // Farther than 10 degrees it is another light: the platform's is added.
    expect(placePlatformMainLight(map(UP, 20), N, light([3, 2, 1]), K, [[1, 0, 0]]).kind).toBe('added');
  });

  it('no intensity, or no capture scale (the estimate is not the prior): nothing is added', () => {
    expect(placePlatformMainLight(map(UP, 20), N, light([0, 0, 0]), K, []).kind).toBe('none');
    expect(placePlatformMainLight(map(UP, 20), N, light([3, 2, 1]), null, []).kind).toBe('none');
    expect(placePlatformMainLight(map(UP, 20), N, light([3, 2, 1]), [1, NaN, 1], []).kind).toBe('none');
  });
});

describe('XrLightEstimation against a stand-in of the WebXR light-estimation API (IWER emulates none of it)', () => {
  // The API's shapes as the Lighting Estimation spec gives them; the probe space's pose is a
  // 30-degree turn about y (so the estimate must be rotated into the capture's space).
  const YAW = (30 * Math.PI) / 180;
  // captureFromProbe as a column-major 4 x 4 (XRRigidTransform.matrix).
  const POSE = Float32Array.of(Math.cos(YAW), 0, -Math.sin(YAW), 0, 0, 1, 0, 0, Math.sin(YAW), 0, Math.cos(YAW), 0, 0, 0, 0, 1);
  const SH = Float32Array.from({ length: 27 }, (_, i) => Math.cos(i));
  const point = (x: number, y: number, z: number) => ({ x, y, z, w: 0 }) as DOMPointReadOnly;
  async function setUp(preferred: string | undefined) {
    const asked: unknown[] = [];
    const probe = Object.assign(new EventTarget(), { probeSpace: { name: 'probe space' } });
    const session = {
      preferredReflectionFormat: preferred,
      requestLightProbe: async (o: unknown) => (asked.push(o), probe),
    } as unknown as XRSession;
    const textures = [{ id: 1 }, { id: 2 }];
    let served = 0;
    (globalThis as Record<string, unknown>).XRWebGLBinding = class {
      getReflectionCubeMap() {
        return textures[served++ % 2];
      }
    };
    const frame = {
      getLightEstimate: () => ({ sphericalHarmonicsCoefficients: SH, primaryLightDirection: point(0, 0, 1), primaryLightIntensity: point(5, 4, 3) }),
      getPose: (space: unknown) => (space === probe.probeSpace ? { transform: { matrix: POSE } } : null),
    } as unknown as XRFrame;
    const light = (await XrLightEstimation.request(session, {} as WebGL2RenderingContext))!;
    return { light, asked, probe, frame };
  }

  it("asks for 'rgba16f' only where the session prefers it, else 'srgba8'", async () => {
    expect((await setUp('rgba16f')).asked).toEqual([{ reflectionFormat: 'rgba16f' }]);
    expect((await setUp(undefined)).asked).toEqual([{ reflectionFormat: 'srgba8' }]);
    expect((await setUp('srgba8')).light.reflectionFormat).toBe('srgba8');
  });

  it("rotates the SH and the main light by the probe space's pose, and gives the cube once per reflectionchange", async () => {
    const { light, probe, frame } = await setUp('rgba16f');
    const e = light.estimate(frame, {} as XRReferenceSpace)!;
    // The main light (probe +z) lands where the pose puts probe +z.
    const expected = [POSE[8]!, POSE[9]!, POSE[10]!];
    e.mainLight!.directionToLight.forEach((v, i) => expect(Math.abs(v - expected[i]!)).toBeLessThan(1e-6));
    // SH: L_C(d) = L_P(R^T d), R = the pose's rotation (probeFromCapture = R^T).
    const d = normalize([0.3, -0.4, 0.8]);
    const dProbe = apply(e.probeFromCapture, d);
    for (let c = 0; c < 3; c++) expect(Math.abs(shAt(e.sh, d, c) - shAt(SH, dProbe, c))).toBeLessThan(1e-5);
    expect(dProbe[0]!).toBeCloseTo(dot(d, [POSE[0]!, POSE[1]!, POSE[2]!]), 6); // R^T d: its x is d . (R's first column)
    // The cube: on the first frame, then only after a reflectionchange.
    expect(light.takeReflection()).toEqual({ id: 1 });
    expect(light.takeReflection()).toBeNull();
    probe.dispatchEvent(new Event('reflectionchange'));
    expect(light.takeReflection()).toEqual({ id: 2 });
    expect(light.takeReflection()).toBeNull();
  });

  it('a non-finite estimate is ignored, not passed on', async () => {
    const { light } = await setUp(undefined);
    const bad = { getLightEstimate: () => ({ sphericalHarmonicsCoefficients: new Float32Array(27).fill(NaN) }), getPose: () => null } as unknown as XRFrame;
    expect(light.estimate(bad, {} as XRReferenceSpace)).toBeNull();
  });
});
