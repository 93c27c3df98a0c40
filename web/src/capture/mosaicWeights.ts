// Which of a build's images a registration against its map actually sees (issue #16).
// A map is a mosaic: each texel holds the Robertson-weighted mean of the images that
// reached it (projectAccumulate.frag: w t f^-1(y) / w t^2), each placed with its own
// orientation error. So a kept image registered to the map is aligned with the images
// under its view, not with the build's mean: measured offset z_j = theta_j + sum_k
// w_jk (u_k - theta_k) (u_k the yaw the build used for image k, theta_k its truth), the
// w_jk the images' shares of the texels in view. (The eval's trace on rooitou showed
// registrations to one map erring by +0.2 and -0.45 degrees, as their views fell on
// different images; under this model their residual was 0.00-0.06 degrees where the
// view fell on the build's images, and the large ones where it fell on the map's fill.)
// The shares are estimated on a grid of rays through the view, each split between the
// images whose frustum holds it by their accumulation weight t^2, the far-field weight
// and the border falloff (the Robertson weight of the pixel value itself is not known
// here).
import type { Intrinsics } from '../common/camera';
import { quatConjugate, quatRotate } from '../common/quat';
import type { Quat } from '../common/vec';

export interface MosaicImage {
  /** The orientation the build accumulated the image with (worldFromCamera). */
  orientation: Quat;
  intrinsics: Intrinsics;
  exposureSeconds: number;
  /** The border falloff's width, as a share of min(width, height) (CaptureOptions.falloffFraction). */
  falloffFraction: number;
  /** The far-field weight the build gave the image (farField.ts; 1 inside the capture radius). */
  imageWeight: number;
}

export interface MosaicView {
  orientation: Quat;
  intrinsics: Intrinsics;
}

/** Rays across the view (columns x rows): one per 4 x 4 pixels of the 160 x 120 registration image. */
export const MOSAIC_GRID = [40, 30] as const;

export interface MosaicShares {
  /** Each image's share of the view's covered rays (sums to 1 when any ray is covered). */
  shares: Float64Array;
  /** The share of rays no image reaches (the map there is fill: older maps, other probes, pull-push). */
  uncovered: number;
  /** Per ray (row-major, row 0 = image top, MOSAIC_GRID): 1 where some image reaches it. */
  covered: Uint8Array;
}

/** Each image's share of the view's map texels, on MOSAIC_GRID rays, each split between the images reaching it by their accumulation weight. */
export function mosaicWeights(view: MosaicView, images: readonly MosaicImage[]): MosaicShares {
  const [cols, rows] = MOSAIC_GRID;
  const shares = new Float64Array(images.length);
  const covered = new Uint8Array(cols * rows);
  const cameraFromWorld = images.map((img) => rotationMatrix(quatConjugate(img.orientation)));
  const t2 = images.map((img) => img.exposureSeconds * img.exposureSeconds * img.imageWeight);
  const k = view.intrinsics;
  const weights = new Float64Array(images.length);
  let hits = 0;
  for (let row = 0; row < rows; row++) {
    for (let col = 0; col < cols; col++) {
      const px = ((col + 0.5) / cols) * k.width;
      const py = ((row + 0.5) / rows) * k.height;
      const world = quatRotate(view.orientation, [(px - k.cx) / k.fx, -(py - k.cy) / k.fy, -1]);
      let total = 0;
      for (let i = 0; i < images.length; i++) {
        const w = t2[i]! * falloffAt(images[i]!, cameraFromWorld[i]!, world);
        weights[i] = w;
        total += w;
      }
      if (!(total > 0)) continue;
      covered[row * cols + col] = 1;
      hits++;
      for (let i = 0; i < images.length; i++) shares[i]! += weights[i]! / total;
    }
  }
  if (hits > 0) for (let i = 0; i < shares.length; i++) shares[i]! /= hits;
  return { shares, uncovered: 1 - hits / (cols * rows), covered };
}

/** Row-major 3 x 3 rotation matrix of a unit quaternion. */
function rotationMatrix(q: Quat): Float64Array {
  const [x, y, z, w] = q;
  return Float64Array.of(
    1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
    2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
    2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
  );
}

/** The border ramp of an image for a world direction, 0 outside its frustum (projectAccumulate.frag's falloff). */
function falloffAt(img: MosaicImage, m: Float64Array, d: readonly number[]): number {
  const cz = m[6]! * d[0]! + m[7]! * d[1]! + m[8]! * d[2]!;
  if (cz >= -1e-6) return 0;
  const cx = m[0]! * d[0]! + m[1]! * d[1]! + m[2]! * d[2]!;
  const cy = m[3]! * d[0]! + m[4]! * d[1]! + m[5]! * d[2]!;
  const k = img.intrinsics;
  const u = k.cx + (k.fx * cx) / -cz;
  const v = k.cy - (k.fy * cy) / -cz;
  if (u < 0 || v < 0 || u >= k.width || v >= k.height) return 0;
  const ramp = Math.max(1, img.falloffFraction * Math.min(k.width, k.height));
  return Math.min(1, Math.min(u, v, k.width - u, k.height - v) / ramp);
}
