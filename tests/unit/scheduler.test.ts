// The capture scheduler through its embind API and the typed wrapper, under Node.
// The maths is tested natively and in wasm by tests/native/*; these tests check the
// shared-array plumbing, the wrapper and the JS-facing behaviour end to end.
import { describe, expect, it } from 'vitest';
import { CoreScheduler, type SchedulerFrame } from '../../web/src/core/captureScheduler';
import { loadNodeCore } from './nodeCore';

const FX = 320 / Math.tan((32 * Math.PI) / 180);

// Unit quaternion (x, y, z, w) of a camera looking along `dir` (its -Z), no roll.
function lookAt(dir: [number, number, number]): [number, number, number, number] {
  const len = Math.hypot(...dir);
  const d = dir.map((v) => v / len) as [number, number, number];
  // Rotation taking -Z to d: axis = (-Z) x d, angle = acos(-Z . d).
  const c = -d[2];
  if (c > 1 - 1e-12) return [0, 0, 0, 1];
  if (c < -1 + 1e-12) return [0, 1, 0, 0];
  // (0, 0, -1) x d = (d[1], -d[0], 0)
  const cross: [number, number, number] = [d[1], -d[0], 0];
  const s = Math.hypot(...cross);
  const half = Math.acos(c) / 2;
  const k = Math.sin(half) / s;
  return [cross[0] * k, cross[1] * k, cross[2] * k, Math.cos(half)];
}

function frame(t: number, id: number, dir: [number, number, number], extra: Partial<SchedulerFrame> = {}): SchedulerFrame {
  return {
    timestampSeconds: t,
    imageId: id,
    position: [0, 1.5, 0],
    orientation: lookAt(dir),
    intrinsics: { fx: FX, fy: FX, cx: 320, cy: 240, width: 640, height: 480 },
    exposure: { seconds: 0, iso: 0, source: 'unknown' },
    canSetExposure: false,
    ...extra,
  };
}

describe('capture scheduler through the wasm API', () => {
  it('exposes the 54 cone directions and the exact covering radius', async () => {
    const { module } = await loadNodeCore();
    const dirs = module.coneDirections();
    expect(dirs).toHaveLength(162);
    for (let i = 0; i < 54; i++) expect(Math.hypot(dirs[3 * i]!, dirs[3 * i + 1]!, dirs[3 * i + 2]!)).toBeCloseTo(1, 14);
    const x2 = (Math.sqrt(13) - 3) / 2;
    const x3 = (Math.sqrt(17) - Math.sqrt(13)) / 2;
    expect(module.coneCoveringRadiusDegrees()).toBeCloseTo((Math.acos(1 / Math.sqrt(1 + x2 * x2 + x3 * x3)) * 180) / Math.PI, 10);
  });

  it('fills a cone with three distinct frames and schedules the first build after N ready cones', async () => {
    const { module } = await loadNodeCore();
    const s = new CoreScheduler(module, { firstBuildReadyCones: 2 });
    const dirs = module.coneDirections();
    const cone = (c: number): [number, number, number] => [dirs[3 * c]!, dirs[3 * c + 1]!, dirs[3 * c + 2]!];
    let id = 1;
    let t = 0;
    const first = s.onFrame(frame(t, id++, cone(4)));
    expect(first).toMatchObject({ status: 0, probe: 0, probeCreated: true, inRadius: true, cone: 4, keep: true, slot: 0 });
    expect(s.onFrame(frame(0.1, id++, cone(4))).keep).toBe(false);
    t = 0.6;
    s.onFrame(frame(t, id++, cone(4)));
    t += 0.6;
    expect(s.onFrame(frame(t, id++, cone(4))).coneBecameReady).toBe(true);
    expect(s.pendingBuilds()).toEqual([]);
    for (let k = 0; k < 3; k++) {
      t += 0.6;
      const d = s.onFrame(frame(t, id++, cone(31)));
      if (k === 2) expect(d.buildNeeded).toBe(true);
    }
    expect(s.pendingBuilds()).toEqual([0]);
    const plan = s.buildPlan(0);
    expect(plan.map((p) => p.cone)).toEqual([4, 4, 4, 31, 31, 31]);
    expect(plan[0]!.intrinsics).toEqual([FX, FX, 320, 240, 640, 480]);
    s.markBuilt(0);
    const info = s.probeInfo(0)!;
    expect(info).toMatchObject({ readyCones: 2, keptImages: 6, built: true, needsBuild: false, buildCount: 1 });
    expect(info.readyByCone[4]).toBe(1);
    const nearest = s.nearestProbes(0.3, 0.2, 1);
    expect(nearest.map((n) => n.probe)).toEqual([0]);
    expect(nearest[0]!.horizontalDistance).toBeCloseTo(Math.hypot(0.3, 0.2), 14);
    s.dispose();
  });

  it('asks for an EV -2/0/+2 bracket when a settable-exposure source enters an empty cone', async () => {
    const { module } = await loadNodeCore();
    const s = new CoreScheduler(module);
    const d = s.onFrame(frame(0, 1, [0, 0, -1], { exposure: { seconds: 1 / 100, iso: 100, source: 'metadata' }, canSetExposure: true }));
    expect(d.requestBracket).toBe(true);
    expect(d.bracketSeconds).toEqual([1 / 400, 1 / 100, 1 / 25]);
    s.dispose();
  });

  it('rejects NaN poses, zero quaternions and negative exposure with specific messages', async () => {
    const { module } = await loadNodeCore();
    const s = new CoreScheduler(module);
    s.onFrame(frame(0, 1, [0, 0, -1]));
    const before = s.serialize();
    const bad: Array<[Partial<SchedulerFrame>, string]> = [
      [{ position: [Number.NaN, 0, 0] }, 'position has a NaN or infinite coordinate'],
      [{ orientation: [0, 0, 0, 0] }, 'orientation is not a finite unit quaternion'],
      [{ exposure: { seconds: -1, iso: 0, source: 'metadata' } }, 'exposure time or ISO is negative or not finite'],
      [{ timestampSeconds: -5 }, 'timestamp is earlier than the previous frame\'s'],
      [{ intrinsics: { fx: 0, fy: 0, cx: 0, cy: 0, width: 640, height: 480 } }, 'intrinsics are not a plausible pinhole camera'],
    ];
    for (const [change, message] of bad) {
      const d = s.onFrame({ ...frame(1, 2, [1, 0, 0]), ...change });
      expect(d.status).not.toBe(0);
      expect(d.statusText).toBe(message);
      expect(s.serialize()).toEqual(before);
    }
    s.dispose();
  });

  it('round-trips its state through bytes and rejects corrupted bytes', async () => {
    const { module } = await loadNodeCore();
    const a = new CoreScheduler(module);
    for (let i = 0; i < 200; i++) a.onFrame(frame(i * 0.3, i + 1, [Math.cos(i), Math.sin(i * 0.7), Math.sin(i)], { position: [Math.sin(i / 9) * 3, 1.5, Math.cos(i / 13) * 3] }));
    const bytes = a.serialize();
    const b = new CoreScheduler(module);
    b.restore(bytes);
    expect(b.serialize()).toEqual(bytes);
    expect(b.probeCount()).toBe(a.probeCount());
    const corrupt = bytes.slice();
    corrupt[bytes.length >> 1]! ^= 1;
    expect(() => b.restore(corrupt)).toThrow('cannot restore capture state: state checksum mismatch (corrupted)');
    expect(b.serialize()).toEqual(bytes);
    a.dispose();
    b.dispose();
  });

  it('keeps a frame outside the capture radius as a far frame, with its distance in the decision and the build plan', async () => {
    const { module } = await loadNodeCore();
    const defaults = module.defaultSchedulerConfig();
    expect(defaults).toMatchObject({ farFieldFrames: true, refreshSeconds: 10 });
    const s = new CoreScheduler(module);
    const dirs = module.coneDirections();
    const cone = (c: number): [number, number, number] => [dirs[3 * c]!, dirs[3 * c + 1]!, dirs[3 * c + 2]!];
    expect(s.onFrame(frame(0, 1, cone(4)))).toMatchObject({ inRadius: true, distanceMetres: 0, keep: true });
    // 0.6, 0.8 from probe 0's centre (the first frame): 1 m, outside r = 0.5 m, same cell.
    const far = s.onFrame(frame(1, 2, cone(4), { position: [0.6, 1.5, 0.8] }));
    expect(far).toMatchObject({ probe: 0, inRadius: false, cone: 4, keep: true, slot: 1 });
    expect(far.distanceMetres).toBeCloseTo(1, 14);
    const plan = s.buildPlan(0);
    expect(plan.map((p) => p.imageId)).toEqual([1, 2]);
    expect(plan[0]!.distanceMetres).toBe(0);
    expect(plan[1]!.distanceMetres).toBeCloseTo(1, 14);
    s.dispose();
    // The thesis's strict radius: the same far frame is dropped, its distance still reported.
    const strict = new CoreScheduler(module, { farFieldFrames: false });
    expect(strict.config.farFieldFrames).toBe(false);
    strict.onFrame(frame(0, 1, cone(4)));
    const dropped = strict.onFrame(frame(1, 2, cone(4), { position: [0.6, 1.5, 0.8] }));
    expect(dropped).toMatchObject({ inRadius: false, cone: -1, keep: false });
    expect(dropped.distanceMetres).toBeCloseTo(1, 14);
    expect(strict.buildPlan(0)).toHaveLength(1);
    strict.dispose();
  });

  it('refreshes a full cone of unknown exposures after refreshSeconds, as configured', async () => {
    const { module } = await loadNodeCore();
    const s = new CoreScheduler(module, { refreshSeconds: 4 });
    for (const t of [0, 1, 2]) expect(s.onFrame(frame(t, t + 1, [0, 0, -1])).keep).toBe(true);
    expect(s.onFrame(frame(3.5, 4, [0, 0, -1])).keep).toBe(false);
    expect(s.onFrame(frame(4, 5, [0, 0, -1]))).toMatchObject({ keep: true, slot: 0, replacedImageId: 1 });
    s.dispose();
  });

  it('makes a first build due by time with one ready cone, before N (firstBuildSeconds)', async () => {
    const { module } = await loadNodeCore();
    expect(module.defaultSchedulerConfig()).toMatchObject({ firstBuildReadyCones: 4, firstBuildSeconds: 4 });
    const s = new CoreScheduler(module);
    expect(s.config.firstBuildSeconds).toBe(4);
    [0.5, 1.1, 1.7].forEach((t, i) => expect(s.onFrame(frame(t, i + 1, [0, 0, -1])).buildNeeded).toBe(false));
    expect(s.probeInfo(0)).toMatchObject({ readyCones: 1, needsBuild: false });
    expect(s.onFrame(frame(4.4, 44, [0, 0, -1])).buildNeeded).toBe(false);
    expect(s.onFrame(frame(4.5, 45, [0, 0, -1]))).toMatchObject({ keep: false, buildNeeded: true });
    expect(s.pendingBuilds()).toEqual([0]);
    s.dispose();
    // Infinity: the N rule only.
    const nOnly = new CoreScheduler(module, { firstBuildSeconds: Number.POSITIVE_INFINITY });
    [0.5, 1.1, 1.7, 100].forEach((t, i) => expect(nOnly.onFrame(frame(t, i + 1, [0, 0, -1])).buildNeeded).toBe(false));
    expect(nOnly.pendingBuilds()).toEqual([]);
    nOnly.dispose();
  });

  it('refuses an invalid configuration with the core\'s reason', async () => {
    const { module } = await loadNodeCore();
    expect(() => new CoreScheduler(module, { captureRadiusMetres: 5 })).toThrow('capture radius must be positive and at most half the grid spacing');
    expect(() => new CoreScheduler(module, { refreshSeconds: -1 })).toThrow('unknown-exposure refresh must be >= 0 seconds (infinity: never)');
    expect(() => new CoreScheduler(module, { refreshSeconds: Number.NaN })).toThrow('unknown-exposure refresh must be >= 0 seconds (infinity: never)');
    new CoreScheduler(module, { refreshSeconds: Number.POSITIVE_INFINITY }).dispose();
    expect(() => new CoreScheduler(module, { firstBuildSeconds: -1 })).toThrow('first-build time must be >= 0 seconds (infinity: N ready cones only)');
    expect(() => new CoreScheduler(module, { firstBuildSeconds: Number.NaN })).toThrow('first-build time must be >= 0 seconds (infinity: N ready cones only)');
  });
});
