// CPU IBL references: SH9 (furnace, against brute-force irradiance), the BRDF lookup
// (against a dense integration), and the brute-force prefilter's limits.
import { describe, expect, it } from 'vitest';
import { brdfScaleBias } from '../../web/src/ibl/reference/brdfLutReference';
import { texelDirection } from '../../web/src/common/cubeMath';
import { sampleCubeSeamless } from '../../web/src/ibl/reference/cubeBilinear';
import { prefilterReference } from '../../web/src/ibl/reference/prefilterReference';
import { bruteForceIrradiance, projectSh9 } from '../../web/src/ibl/reference/shReference';
import { sh9Irradiance } from '../../web/src/ibl/sh9';

const constantCube = (v: number, n: number) => Array.from({ length: 6 }, () => new Float32Array(n * n * 4).fill(v));

// A smooth, coloured environment: a sky gradient and a warm lobe.
function smoothCube(n: number): Float32Array[] {
  return Array.from({ length: 6 }, (_, f) => {
    const face = new Float32Array(n * n * 4);
    for (let j = 0; j < n; j++)
      for (let i = 0; i < n; i++) {
        const d = texelDirection(f, i, j, n);
        const sun = Math.max(0, d[0] * 0.6 + d[1] * 0.7 + d[2] * 0.4) ** 4;
        face.set([0.3 + 0.5 * d[1] + 2 * sun, 0.4 + 0.3 * d[1] + 1.5 * sun, 0.6 + 0.2 * d[1] + sun, 1], (j * n + i) * 4);
      }
    return face;
  });
}

describe('SH9 irradiance', () => {
  it('white furnace: a constant radiance L gives irradiance pi L (1e-4 relative)', () => {
    const L = 2.5;
    const c = projectSh9(constantCube(L, 16), 16);
    for (const n of [[0, 1, 0], [1, 0, 0], [0.6, -0.8, 0], [0, 0, -1]]) {
      const e = sh9Irradiance(c, n);
      for (const v of e) expect(Math.abs(v / (Math.PI * L) - 1)).toBeLessThan(1e-4);
    }
    // The brute-force reference agrees with pi L too (its discretisation is the check).
    const b = bruteForceIrradiance(constantCube(L, 32), 32, [0, 1, 0]);
    expect(Math.abs(b[0] / (Math.PI * L) - 1)).toBeLessThan(2e-3);
  });

  it('matches brute-force hemisphere integration on a smooth environment', () => {
    const n = 24;
    const cube = smoothCube(n);
    const c = projectSh9(cube, n);
    let sq = 0;
    let ref = 0;
    for (let k = 0; k < 200; k++) {
      const z = 1 - (2 * (k + 0.5)) / 200;
      const r = Math.sqrt(1 - z * z);
      const phi = k * 2.399963;
      const nrm = [r * Math.cos(phi), z, r * Math.sin(phi)];
      const e = sh9Irradiance(c, nrm);
      const b = bruteForceIrradiance(cube, n, nrm);
      for (let ch = 0; ch < 3; ch++) (sq += (e[ch]! - b[ch]!) ** 2), (ref += b[ch]! ** 2);
    }
    expect(Math.sqrt(sq / ref)).toBeLessThan(0.01);
  });
});

describe('split-sum BRDF lookup', () => {
  // Quasi-Monte Carlo error of 1024 points is largest at grazing NoV (we measured 8e-3
  // at NoV 0.1); the GPU is checked against this reference with the same points.
  it('1024 Hammersley samples agree with a 65536-sample integration within 1e-2', () => {
    for (const [nov, r] of [[0.1, 0.2], [0.5, 0.5], [0.9, 0.8], [0.3, 1]] as const) {
      const a = brdfScaleBias(nov, r, 1024);
      const b = brdfScaleBias(nov, r, 65536);
      expect(Math.abs(a[0] - b[0])).toBeLessThan(1e-2);
      expect(Math.abs(a[1] - b[1])).toBeLessThan(1e-2);
    }
  });

  it('a smooth surface seen head-on reflects F0: scale 1, bias 0; energy never exceeds 1', () => {
    const [a, b] = brdfScaleBias(1, 0.02, 4096);
    expect(a).toBeCloseTo(1, 2);
    expect(b).toBeCloseTo(0, 2);
    for (const nov of [0.05, 0.3, 0.7, 1]) for (const r of [0.1, 0.5, 1]) {
      const [x, y] = brdfScaleBias(nov, r, 1024);
      expect(x + y).toBeLessThanOrEqual(1.0001);
    }
  });
});

describe('brute-force prefilter', () => {
  it('keeps a constant environment constant', () => {
    for (const alpha of [0.5, 0.01]) {
      const flat = prefilterReference(constantCube(3, 8), 8, 4, alpha);
      for (const f of flat) for (let k = 0; k < f.length; k += 4) expect(f[k]).toBeCloseTo(3, 10);
    }
  });

  it('under a texel-wide lobe it returns the bilinear read between texel centres, not the nearest texel', () => {
    // A 16-px cube (1 added: no channel near 0) read at 6-px directions (off the source's
    // centres) at alpha = 0.005, the lobe a tenth of a texel wide: the split texels'
    // quadrature must give the seamless bilinear radiance. 2e-3: the bilinear surface's
    // kinks under the lobe and the 32-part split's spacing (measured 1e-3). A sum over
    // texel centres misses it by up to half a texel's difference (measured 3.3%).
    const cube = smoothCube(16).map((f) => f.map((v, k) => (k % 4 === 3 ? v : v + 1)));
    const sharp = prefilterReference(cube, 16, 6, 0.005);
    const want = new Float64Array(3);
    let worst = 0;
    for (let f = 0; f < 6; f++) for (let j = 0; j < 6; j++) for (let i = 0; i < 6; i++) {
      sampleCubeSeamless(cube, 16, texelDirection(f, i, j, 6), want);
      for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(sharp[f]![(j * 6 + i) * 4 + c]! / want[c]! - 1));
    }
    console.log(`split reference against the bilinear read: worst ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(2e-3);
  });

  it('the seamless bilinear read is continuous across a face edge and exact at texel centres', () => {
    const cube = smoothCube(8);
    const a = new Float64Array(3);
    const b = new Float64Array(3);
    sampleCubeSeamless(cube, 8, texelDirection(2, 3, 5, 8), a);
    expect(a[0]).toBeCloseTo(cube[2]![(5 * 8 + 3) * 4]!, 6);
    // Either side of the +X / +Y edge (x = y), 1e-6 rad apart.
    const e = 1e-6;
    sampleCubeSeamless(cube, 8, [0.7, 0.7 - e, 0.14], a);
    sampleCubeSeamless(cube, 8, [0.7, 0.7 + e, 0.14], b);
    for (let c = 0; c < 3; c++) expect(Math.abs(a[c]! - b[c]!)).toBeLessThan(1e-4);
  });
});
