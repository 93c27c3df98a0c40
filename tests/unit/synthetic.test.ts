// The synthetic camera's model on the CPU: response curves, exposure modes, pose error,
// trajectories, the equirect mapping, noise statistics, determinism, and the
// synthetic -> record -> replay -> record round trip.
import { createHash } from 'node:crypto';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import jpeg from 'jpeg-js';
import { describe, expect, it } from 'vitest';
import { quatConjugate, quatMultiply, quatRotate } from '../../web/src/common/quat';
import { recordSession } from '../../web/src/sources/recorder';
import { ReplaySource } from '../../web/src/sources/replaySource';
import { SessionReader } from '../../web/src/sources/sessionReader';
import { MemorySink, SessionWriter } from '../../web/src/sources/sessionWriter';
import { inverseResponseTable, responseDecode, responseEncode, sCurveEncode } from '../../web/src/common/cameraResponse';
import { renderFrameCpu } from '../../web/src/sources/synthetic/cpuRenderer';
import { type Panorama, decodeHdr } from '../../web/src/common/panorama';
import { DEFAULT_SYNTHETIC, REALISTIC_POSES, type SyntheticConfig, intrinsicsOf, planSession } from '../../web/src/sources/synthetic/plan';
import { SENSOR } from '../../web/src/sources/synthetic/sensor';
import { syntheticFrame, syntheticHeader } from '../../web/src/sources/synthetic/syntheticSession';
import { eurocTrajectory, parseEurocCsv, proceduralTrajectory } from '../../web/src/sources/synthetic/trajectory';
import { decodeWithJpegJs } from './helpers/jpegDecoder';

const assets = path.join(process.env['LUMICAP_CACHE'] ?? path.join(os.homedir(), '.cache', 'lumicap'), 'assets');
const hdrPath = path.join(assets, 'hdri', 'lebombo_1k.hdr');

function constantPanorama(value: number, w = 64, h = 32): Panorama {
  return { width: w, height: h, rgba: new Float32Array(w * h * 4).fill(value) };
}

const small: SyntheticConfig = { ...DEFAULT_SYNTHETIC, width: 64, height: 48, durationSeconds: 1.2, fps: 10, encoding: 'jpeg' };
const optionsOf = (c: SyntheticConfig) => ({ intrinsics: intrinsicsOf(c), response: c.response, radianceScale: c.radianceScale, noise: c.noise, seed: c.seed });

describe('camera response curves', () => {
  for (const name of ['srgb', 'lumicap-s-curve'] as const) {
    it(`${name}: decode inverts encode, 0 -> 0, 1 -> 1, monotonic table`, () => {
      for (let x = 0; x <= 1; x += 1 / 64) expect(responseDecode(name, responseEncode(name, x))).toBeCloseTo(x, 12);
      expect(responseEncode(name, 0)).toBe(0);
      expect(responseEncode(name, 1)).toBeCloseTo(1, 12);
      expect(responseEncode(name, 7)).toBeCloseTo(1, 12); // saturation
      const t = inverseResponseTable(name);
      expect(t).toHaveLength(256);
      for (let i = 1; i < 256; i++) expect(t[i]!).toBeGreaterThan(t[i - 1]!);
    });
  }
  it('the S-curve is S-shaped in the gamma-encoded domain: steeper in the middle than at the ends', () => {
    const slope = (u: number) => (sCurveEncode((u + 1e-4) ** 2.2) - sCurveEncode(u ** 2.2)) / 1e-4;
    expect(slope(0.5)).toBeGreaterThan(1.5 * slope(0.05));
    expect(slope(0.5)).toBeGreaterThan(1.5 * slope(0.95));
  });
});

describe('exposure modes and pose error', () => {
  const pano = constantPanorama(0.5);
  const traj = proceduralTrajectory(3, 6);
  it('bracketed: bursts of three at EV -2/0/+2 around a held metered exposure', () => {
    const plan = planSession({ ...small, durationSeconds: 6, exposure: 'bracketed' }, traj, pano);
    for (let i = 0; i + 2 < plan.length; i += 3) {
      expect(plan[i + 1]!.exposureSeconds / plan[i]!.exposureSeconds).toBeCloseTo(4, 9);
      expect(plan[i + 2]!.exposureSeconds / plan[i + 1]!.exposureSeconds).toBeCloseTo(4, 9);
      expect(plan[i]!.exposureSource).toBe('requested');
    }
  });
  it('auto: meters to 18% grey within the phone range; locked: constant', () => {
    const auto = planSession({ ...small, exposure: 'auto' }, traj, pano);
    // Constant radiance 0.5, gain 100: target 0.18 / 50 = 3.6 ms.
    for (const f of auto) expect(f.exposureSeconds).toBeCloseTo(0.18 / 50, 9);
    const dark = planSession({ ...small, exposure: 'auto' }, traj, constantPanorama(1e-5));
    for (const f of dark) expect(f.exposureSeconds).toBe(SENSOR.maxExposureSeconds);
    const locked = planSession({ ...small, exposure: 'locked' }, traj, pano);
    expect(new Set(locked.map((f) => f.exposureSeconds)).size).toBe(1);
  });
  it('auto-exposure lags a step in brightness with a 0.3 s time constant', () => {
    // Left half of the panorama bright, right half dark; a camera that turns.
    const p = constantPanorama(0.05, 64, 32);
    for (let y = 0; y < 32; y++) for (let x = 0; x < 32; x++) for (let c = 0; c < 3; c++) p.rgba[(y * 64 + x) * 4 + c] = 5;
    const turn = { durationSeconds: 3, poseAt: (t: number) => ({ position: [0, 1.5, 0] as [number, number, number], orientation: (t < 1 ? [0, Math.sin(Math.PI / 4), 0, Math.cos(Math.PI / 4)] : [0, -Math.sin(Math.PI / 4), 0, Math.cos(Math.PI / 4)]) as [number, number, number, number] }) };
    const plan = planSession({ ...small, durationSeconds: 3, fps: 100, exposure: 'auto' }, turn, p);
    const before = Math.log(plan[99]!.exposureSeconds);
    const after = Math.log(plan[299]!.exposureSeconds);
    const at = Math.log(plan[129]!.exposureSeconds); // 0.3 s after the step (frame 100 is the step)
    expect((at - before) / (after - before)).toBeCloseTo(1 - Math.exp(-1), 1);
  });
  it('yaw drift accumulates at the configured rate; clean poses report the truth', () => {
    const plan = planSession({ ...small, durationSeconds: 60, fps: 1, poseError: { ...REALISTIC_POSES, jitterDegrees: 0, positionNoiseMetres: 0 } }, proceduralTrajectory(5, 60), pano);
    const last = plan[59]!;
    const delta = quatMultiply(last.reportedPose.orientation, quatConjugate(last.truePose.orientation));
    expect((2 * Math.asin(Math.hypot(delta[0], delta[1], delta[2])) * 180) / Math.PI).toBeCloseTo(3 * (59 / 60), 6);
    expect(Math.abs(delta[1])).toBeCloseTo(Math.hypot(delta[0], delta[1], delta[2]), 9); // about world Y
    const clean = planSession({ ...small, durationSeconds: 2 }, proceduralTrajectory(5, 2), pano);
    for (const f of clean) {
      f.reportedPose.position.forEach((v, i) => expect(v).toBeCloseTo(f.truePose.position[i]!, 12));
      f.reportedPose.orientation.forEach((v, i) => expect(v).toBeCloseTo(f.truePose.orientation[i]!, 12));
    }
  });
});

describe('trajectories', () => {
  const angularSpeeds = (poseAt: (t: number) => { orientation: number[] }, seconds: number, dt: number) => {
    const out: number[] = [];
    for (let t = 0; t + dt <= seconds; t += dt) {
      const d = quatMultiply(poseAt(t + dt).orientation, quatConjugate(poseAt(t).orientation));
      out.push((2 * Math.asin(Math.min(1, Math.hypot(d[0], d[1], d[2]))) * 180) / Math.PI / dt);
    }
    return out;
  };
  it('EuRoC V1_02 gives a room-sized, hand-held-rate 60 s walk', () => {
    const csv = fs.readFileSync(path.join(assets, 'trajectories', 'V102_groundtruth.csv'), 'utf8');
    const tr = eurocTrajectory(parseEurocCsv(csv), 60);
    expect(tr.durationSeconds).toBe(60);
    const speeds = angularSpeeds(tr.poseAt, 60, 0.1);
    const mean = speeds.reduce((a, b) => a + b, 0) / speeds.length;
    expect(mean).toBeGreaterThan(10); // it really moves (deg/s)
    expect(Math.max(...speeds)).toBeLessThan(400); // hand-held, not a spin
    for (let t = 0; t <= 60; t += 0.5) expect(Math.hypot(tr.poseAt(t).position[0], tr.poseAt(t).position[2])).toBeLessThanOrEqual(1.5 + 1e-9);
    tr.poseAt(0).orientation.forEach((v, i) => expect(v).toBeCloseTo([0, 0, 0, 1][i]!, 12));
  });
  it('procedural: looks up and down, sweeps yaw, steps 0.5-2 m, stays in the room', () => {
    const tr = proceduralTrajectory(11, 60);
    let minPitch = 0;
    let maxPitch = 0;
    let travelled = 0;
    let last = tr.poseAt(0).position;
    for (let t = 0; t <= 60; t += 0.05) {
      const p = tr.poseAt(t);
      const fwd = quatRotate(p.orientation, [0, 0, -1]);
      const pitch = (Math.asin(fwd[1]) * 180) / Math.PI;
      minPitch = Math.min(minPitch, pitch);
      maxPitch = Math.max(maxPitch, pitch);
      travelled += Math.hypot(p.position[0] - last[0], p.position[2] - last[2]);
      last = p.position;
      expect(Math.max(Math.abs(p.position[0]), Math.abs(p.position[2]))).toBeLessThanOrEqual(2);
    }
    expect(maxPitch).toBeGreaterThan(20);
    expect(minPitch).toBeLessThan(-20);
    expect(travelled).toBeGreaterThan(2);
    expect(Math.max(...angularSpeeds(tr.poseAt, 60, 0.1))).toBeLessThan(200);
  });
});

describe('CPU reference renderer', () => {
  it('maps directions through the equirect convention: a bright texel lands at the image centre', () => {
    const pano = constantPanorama(0, 64, 32);
    // Texel (40, 10): u = 40.5/64, v = 10.5/32 -> longitude and latitude of its centre.
    const lon = (40.5 / 64 - 0.5) * 2 * Math.PI;
    const lat = (10.5 / 32) * Math.PI;
    for (let c = 0; c < 3; c++) pano.rgba[(10 * 64 + 40) * 4 + c] = 1000;
    const dir = [Math.sin(lat) * Math.sin(lon), Math.cos(lat), -Math.sin(lat) * Math.cos(lon)];
    // Orientation taking -Z to dir.
    const axis = [dir[1]!, -dir[0]!, 0];
    const s = Math.hypot(...axis);
    const half = Math.acos(-dir[2]!) / 2;
    const q = [(axis[0]! / s) * Math.sin(half), (axis[1]! / s) * Math.sin(half), 0, Math.cos(half)] as [number, number, number, number];
    const c: SyntheticConfig = { ...small, width: 31, height: 31, hfovDegrees: 20, noise: false, response: 'srgb' };
    // Exposure low enough that nothing saturates: the bilinear footprint is symmetric
    // about the texel centre, so its linear-light centroid is where the texel lands.
    const frame = { index: 0, timestampSeconds: 0, truePose: { position: [0, 0, 0] as [number, number, number], orientation: q }, reportedPose: { position: [0, 0, 0] as [number, number, number], orientation: q }, exposureSeconds: 1e-6, exposureSource: 'metadata' as const, iso: 100 };
    const rgba = renderFrameCpu(pano, frame, optionsOf(c));
    let sum = 0;
    let sx = 0;
    let sy = 0;
    for (let i = 0; i < 31 * 31; i++) {
      const v = responseDecode('srgb', rgba[i * 4]! / 255);
      sum += v;
      sx += v * ((i % 31) + 0.5);
      sy += v * (Math.floor(i / 31) + 0.5);
    }
    expect(sum).toBeGreaterThan(0.5);
    // Image centre is (15.5, 15.5); 0.5 px covers the 8-bit quantisation of the weights.
    expect(sx / sum).toBeCloseTo(15.5, 0);
    expect(sy / sum).toBeCloseTo(15.5, 0);
    expect(Math.abs(sx / sum - 15.5)).toBeLessThan(0.5);
    expect(Math.abs(sy / sum - 15.5)).toBeLessThan(0.5);
  });

  it('noise has the modelled standard deviation (shot + read), measured on a flat field', () => {
    const c: SyntheticConfig = { ...small, width: 128, height: 96, response: 'srgb', noise: true };
    const pano = constantPanorama(0.002, 64, 32);
    const frame = { index: 3, timestampSeconds: 0, truePose: { position: [0, 0, 0] as [number, number, number], orientation: [0, 0, 0, 1] as [number, number, number, number] }, reportedPose: { position: [0, 0, 0] as [number, number, number], orientation: [0, 0, 0, 1] as [number, number, number, number] }, exposureSeconds: 1, exposureSource: 'metadata' as const, iso: 400 };
    // Linear exposure 0.002 * 1 * 100 * 4 = 0.8; sRGB-decode the codes back to linear.
    const rgba = renderFrameCpu(pano, frame, optionsOf(c));
    const values: number[] = [];
    for (let i = 0; i < rgba.length; i += 4) values.push(responseDecode('srgb', rgba[i]! / 255));
    const mean = values.reduce((a, b) => a + b, 0) / values.length;
    const sd = Math.sqrt(values.reduce((a, b) => a + (b - mean) ** 2, 0) / values.length);
    const model = Math.sqrt(0.8 * (4 / SENSOR.fullWell) + SENSOR.readNoise ** 2);
    expect(mean).toBeCloseTo(0.8, 2);
    // 12288 samples: the sample sd is within ~1.3% of the truth; 8-bit quantisation adds
    // (step 0.0035 at this level)^2 / 12 in quadrature, about 3% of the variance.
    expect(sd / model).toBeGreaterThan(0.95);
    expect(sd / model).toBeLessThan(1.1);
  });

  it('is deterministic: the same seed gives byte-identical frames, another seed other noise', () => {
    const pano = decodeHdr(new Uint8Array(fs.readFileSync(hdrPath)));
    const hashFrames = (seed: number) => {
      const c = { ...small, seed };
      const plan = planSession(c, proceduralTrajectory(seed, c.durationSeconds), pano).slice(0, 3);
      const h = createHash('sha256');
      for (const f of plan) h.update(renderFrameCpu(pano, f, optionsOf(c)));
      return h.digest('hex');
    };
    expect(hashFrames(7)).toBe(hashFrames(7));
    expect(hashFrames(7)).not.toBe(hashFrames(8));
  });
});

describe('record / replay round trip', () => {
  it('synthetic -> record -> replay -> record gives identical bytes, frames and metadata', async () => {
    const pano = decodeHdr(new Uint8Array(fs.readFileSync(hdrPath)));
    const c: SyntheticConfig = { ...small, poseError: REALISTIC_POSES };
    const plan = planSession(c, proceduralTrajectory(c.seed, c.durationSeconds), pano);
    const sink = new MemorySink();
    const writer = new SessionWriter(syntheticHeader(c, 'a'.repeat(64), 'test'), sink);
    const originals = [];
    for (const p of plan) {
      const f = await syntheticFrame(c, p, (x) => renderFrameCpu(pano, x, optionsOf(c)), async (rgba, w, h) => ({ bytes: new Uint8Array(jpeg.encode({ data: rgba, width: w, height: h }, 90).data), mimeType: 'image/jpeg' }));
      originals.push(f);
      writer.addFrame(f);
    }
    writer.finish();
    const first = sink.bytes();
    const replay = new ReplaySource(SessionReader.fromBytes(first), decodeWithJpegJs, 'round-trip');
    expect(replay.frameCount).toBe(plan.length);
    for (let i = 0; i < plan.length; i++) {
      const f = await replay.frame(i);
      const o = originals[i]!;
      expect(f.timestampSeconds).toBe(o.timestampSeconds);
      expect(f.worldFromCamera).toEqual(o.worldFromCamera);
      expect(f.exposure).toEqual(o.exposure);
      expect(f.intrinsics).toEqual(o.intrinsics);
      expect(f.groundTruth).toEqual(o.groundTruth);
      expect(f.image.encoded!.bytes).toEqual(o.image.encoded!.bytes);
    }
    const again = new MemorySink();
    await recordSession(replay, again);
    expect(createHash('sha256').update(again.bytes()).digest('hex')).toBe(createHash('sha256').update(first).digest('hex'));
  });
});
