// CPU reference renderer of synthetic frames: slow, straightforward, independent of
// the GPU path (shaders/passes/synthetic_camera.frag), which the tests compare it with.
// Also used in Node to make the bundled demo session at set-up.
import { pcgHash } from '../../common/rng';
import { quatRotate } from '../../common/quat';
import type { Intrinsics } from '../../common/camera';
import { type ResponseName, responseEncode } from '../../common/cameraResponse';
import { type Panorama, sampleEquirect } from '../../common/panorama';
import type { PlannedFrame } from './plan';
import { SENSOR } from './sensor';

export interface CpuRenderOptions {
  intrinsics: Intrinsics;
  response: ResponseName;
  radianceScale: number;
  noise: boolean;
  seed: number;
}

/** Standard normal from two 32-bit hashes (Box-Muller on 24-bit uniforms, as the shader). */
export function hashNormal(seed: number, frame: number, index: number): number {
  const h1 = pcgHash(seed, frame, 2 * index);
  const h2 = pcgHash(seed, frame, 2 * index + 1);
  const u1 = ((h1 >>> 8) + 0.5) / 16777216;
  const u2 = (h2 >>> 8) / 16777216;
  return Math.sqrt(-2 * Math.log(u1)) * Math.cos(2 * Math.PI * u2);
}

/** Renders one planned frame to RGBA8, row 0 at the top. */
export function renderFrameCpu(pano: Panorama, frame: PlannedFrame, o: CpuRenderOptions): Uint8Array {
  const { width, height, fx, fy, cx, cy } = o.intrinsics;
  const out = new Uint8Array(width * height * 4);
  const gain = frame.exposureSeconds * o.radianceScale * (frame.iso / 100);
  const shotScale = frame.iso / 100 / SENSOR.fullWell;
  const q = frame.truePose.orientation;
  const rgb = [0, 0, 0];
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const d = quatRotate(q, [(x + 0.5 - cx) / fx, -(y + 0.5 - cy) / fy, -1]);
      const n = Math.hypot(d[0], d[1], d[2]);
      sampleEquirect(pano, d[0] / n, d[1] / n, d[2] / n, rgb);
      const p = y * width + x;
      for (let c = 0; c < 3; c++) {
        let v = rgb[c]! * gain;
        if (o.noise) v += Math.sqrt(Math.max(v, 0) * shotScale + SENSOR.readNoise * SENSOR.readNoise) * hashNormal(o.seed, frame.index, p * 3 + c);
        out[p * 4 + c] = Math.round(255 * responseEncode(o.response, v, c));
      }
      out[p * 4 + 3] = 255;
    }
  }
  return out;
}
