// Everything about a synthetic session except its pixels, computed up front from the
// config and its seed: true poses, reported poses (with drift and noise), exposures.
// The GPU renderer and the CPU reference both render from this plan.
import { SplitMix64 } from '../../common/rng';
import { quatFromAxisAngle, quatMultiply, quatNormalize, quatRotate } from '../../common/quat';
import type { Intrinsics, Pose } from '../../common/camera';
import type { Vec3 } from '../../common/vec';
import { CALIBRATION_BRACKET_EV, type ExposureSourceKind } from '../frame';
import type { ResponseName } from '../../common/cameraResponse';
import { type Panorama, luminance, sampleEquirect } from '../../common/panorama';
import { SENSOR } from './sensor';
import type { Trajectory } from './trajectory';

export type ExposureMode = 'locked' | 'bracketed' | 'auto';

/**
 * What the simulated camera tells the capture: 'full' (the metadata camera: exposure
 * times and the response curve, which no phone browser gives; an upper bound) or 'none'
 * (the phone-like camera: WebXR raw camera access gives pixels only). The ground truth
 * keeps the true values either way.
 */
export type CameraMetadata = 'full' | 'none';

export interface PoseErrorModel {
  yawDriftDegreesPerMinute: number;
  jitterDegrees: number;
  positionNoiseMetres: number;
}

export const CLEAN_POSES: PoseErrorModel = { yawDriftDegreesPerMinute: 0, jitterDegrees: 0, positionNoiseMetres: 0 };
export const REALISTIC_POSES: PoseErrorModel = { yawDriftDegreesPerMinute: 3, jitterDegrees: 0.15, positionNoiseMetres: 0.005 };

export interface SyntheticConfig {
  panoramaName: string;
  seed: number;
  durationSeconds: number;
  fps: number;
  width: number;
  height: number;
  hfovDegrees: number;
  /** Fixed camera roll: 0 landscape, 90 portrait, anything between. */
  rollDegrees: number;
  exposure: ExposureMode;
  cameraMetadata: CameraMetadata;
  bracketStopsEv: number;
  iso: number;
  radianceScale: number;
  response: ResponseName;
  noise: boolean;
  encoding: 'png' | 'jpeg';
  jpegQuality: number;
  poseError: PoseErrorModel;
}

export const DEFAULT_SYNTHETIC: SyntheticConfig = {
  panoramaName: 'lebombo_1k.hdr',
  seed: 1,
  durationSeconds: 20,
  fps: 10,
  width: 640,
  height: 480,
  hfovDegrees: 64,
  rollDegrees: 0,
  exposure: 'bracketed',
  cameraMetadata: 'full',
  bracketStopsEv: 2,
  iso: 100,
  radianceScale: 100,
  response: 'lumicap-s-curve',
  noise: true,
  encoding: 'jpeg',
  jpegQuality: 0.92,
  poseError: CLEAN_POSES,
};

export interface PlannedFrame {
  index: number;
  timestampSeconds: number;
  truePose: Pose;
  reportedPose: Pose;
  exposureSeconds: number;
  exposureSource: ExposureSourceKind;
  iso: number;
}

export function intrinsicsOf(c: Pick<SyntheticConfig, 'width' | 'height' | 'hfovDegrees'>): Intrinsics {
  const f = c.width / 2 / Math.tan((c.hfovDegrees * Math.PI) / 360);
  return { fx: f, fy: f, cx: c.width / 2, cy: c.height / 2, width: c.width, height: c.height };
}

/** Mean luminance the camera sees, from a 16x12 grid of rays: what a phone meters. */
export function meterLuminance(pano: Panorama, pose: Pose, k: Intrinsics): number {
  const rgb = [0, 0, 0];
  let sum = 0;
  for (let j = 0; j < 12; j++) {
    for (let i = 0; i < 16; i++) {
      const u = ((i + 0.5) / 16) * k.width;
      const v = ((j + 0.5) / 12) * k.height;
      const d = quatRotate(pose.orientation, [(u - k.cx) / k.fx, -(v - k.cy) / k.fy, -1]);
      const n = Math.hypot(...d);
      sampleEquirect(pano, d[0] / n, d[1] / n, d[2] / n, rgb);
      sum += luminance(rgb[0]!, rgb[1]!, rgb[2]!);
    }
  }
  return sum / 192;
}

const clampExposure = (t: number) => Math.min(SENSOR.maxExposureSeconds, Math.max(SENSOR.minExposureSeconds, t));

/** The exposure (s) the camera meters for a view: its metering target over the view's luminance times the gain. */
export function meteredExposure(pano: Panorama, pose: Pose, k: Intrinsics, gain: number): number {
  return clampExposure(SENSOR.meteringTarget / (gain * Math.max(meterLuminance(pano, pose, k), 1e-9)));
}

/** Auto-exposure: one step of dt seconds towards the target, a first-order lag in log time. */
export function autoExposureStep(current: number, target: number, dtSeconds: number): number {
  return Math.exp(Math.log(current) + (1 - Math.exp(-dtSeconds / SENSOR.autoExposureLagSeconds)) * (Math.log(target) - Math.log(current)));
}

/**
 * The camera's calibration bracket (thesis 3.3.1, 4.2): exposures CALIBRATION_BRACKET_EV
 * around the metered one, of a still view (the first frame's true pose), as a phone takes
 * them in manual exposure before AR. Frame indices 1e6 + k keep their noise apart from
 * the session's frames.
 */
export function planCalibrationBracket(config: SyntheticConfig, first: PlannedFrame, pano: Panorama): PlannedFrame[] {
  const k = intrinsicsOf(config);
  const gain = config.radianceScale * (config.iso / 100);
  const metered = meteredExposure(pano, first.truePose, k, gain);
  return CALIBRATION_BRACKET_EV.map((ev, i) => ({
    index: 1_000_000 + i, timestampSeconds: 0, truePose: first.truePose, reportedPose: first.truePose,
    exposureSeconds: clampExposure(metered * 2 ** ev), exposureSource: 'requested', iso: config.iso,
  }));
}

export function planSession(config: SyntheticConfig, trajectory: Trajectory, pano: Panorama): PlannedFrame[] {
  const rng = new SplitMix64(config.seed * 7919 + 17);
  const k = intrinsicsOf(config);
  const count = Math.max(1, Math.floor(Math.min(config.durationSeconds, trajectory.durationSeconds) * config.fps));
  const roll = quatFromAxisAngle([0, 0, 1], (config.rollDegrees * Math.PI) / 180);
  const gain = config.radianceScale * (config.iso / 100);
  const start = trajectory.poseAt(0).position;
  const frames: PlannedFrame[] = [];
  let metered = 0; // auto-exposure state, seconds
  let burstCentre = 0; // bracketed: the metered exposure held for a 3-frame burst
  for (let i = 0; i < count; i++) {
    const t = i / config.fps;
    const base = trajectory.poseAt(t);
    const truePose: Pose = { position: base.position, orientation: quatNormalize(quatMultiply(base.orientation, roll)) };
    // Auto-exposure follows the metered target with a first-order lag in log time.
    const target = meteredExposure(pano, truePose, k, gain);
    metered = i === 0 ? target : autoExposureStep(metered, target, 1 / config.fps);
    let exposureSeconds: number;
    let exposureSource: ExposureSourceKind;
    if (config.exposure === 'locked') {
      exposureSeconds = frames[0]?.exposureSeconds ?? metered;
      exposureSource = 'metadata';
    } else if (config.exposure === 'auto') {
      exposureSeconds = clampExposure(metered);
      exposureSource = 'metadata';
    } else {
      if (i % 3 === 0) burstCentre = metered;
      const ev = [-config.bracketStopsEv, 0, config.bracketStopsEv][i % 3]!;
      exposureSeconds = clampExposure(burstCentre * 2 ** ev);
      exposureSource = 'requested';
    }
    if (config.cameraMetadata === 'none') exposureSource = 'unknown';
    frames.push({ index: i, timestampSeconds: t, truePose, reportedPose: reportPose(truePose, t, start, config.poseError, rng), exposureSeconds, exposureSource, iso: config.iso });
  }
  return frames;
}

// The tracker's view: the world frame slowly rotates in yaw about the start point
// (visual-inertial odometry drifts in yaw), plus per-frame jitter and position noise.
function reportPose(truth: Pose, t: number, start: Vec3, e: PoseErrorModel, rng: SplitMix64): Pose {
  const drift = quatFromAxisAngle([0, 1, 0], ((e.yawDriftDegreesPerMinute * t) / 60) * (Math.PI / 180));
  const rel: Vec3 = [truth.position[0] - start[0], truth.position[1] - start[1], truth.position[2] - start[2]];
  const moved = quatRotate(drift, rel);
  const sigma = e.positionNoiseMetres;
  const position: Vec3 = [start[0] + moved[0] + sigma * rng.normal(), start[1] + moved[1] + sigma * rng.normal(), start[2] + moved[2] + sigma * rng.normal()];
  const j = (e.jitterDegrees * Math.PI) / 180;
  const jitter = quatNormalize([(j / 2) * rng.normal(), (j / 2) * rng.normal(), (j / 2) * rng.normal(), 1]);
  return { position, orientation: quatNormalize(quatMultiply(quatMultiply(drift, jitter), truth.orientation)) };
}
