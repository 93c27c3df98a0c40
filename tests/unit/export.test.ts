// Exports (web/src/export): the panorama against the analytic function the cube was made
// from, and each file read back by an independent reader (three.js's HDRLoader and
// EXRLoader, ktx-parse's reader) within the format's stated precision.
import { read as readKtx2, VK_FORMAT_R16G16B16A16_SFLOAT } from 'ktx-parse';
import { DataUtils, FloatType, SphericalHarmonics3, Vector3 } from 'three';
import { EXRLoader } from 'three/examples/jsm/loaders/EXRLoader.js';
import { HDRLoader } from 'three/examples/jsm/loaders/HDRLoader.js';
import { describe, expect, it } from 'vitest';
import { texelDirection } from '../../web/src/common/cubeMath';
import { floatToHalf, halfToFloat, halvesToFloats } from '../../web/src/common/half';
import { cubeToEquirect } from '../../web/src/export/equirect';
import { encodeExr } from '../../web/src/export/exrFile';
import { encodeKtx2Cube } from '../../web/src/export/ktx2Cube';
import { sidecarOf } from '../../web/src/export/probeExport';
import type { ProbeSnapshot } from '../../web/src/export/probeSnapshot';
import { encodeRadianceHdr } from '../../web/src/export/radianceHdr';
import { SplitMix64 } from '../../web/src/common/rng';

const seeded = (seed: number) => {
  const r = new SplitMix64(seed);
  return () => r.uniform();
};

// An asymmetric smooth function of direction: a swapped or mirrored axis changes it.
const field = (d: readonly number[]) => [0.5 + 0.4 * d[0]!, 0.5 + 0.3 * d[1]!, 0.5 - 0.2 * d[2]!, 0.25 + 0.5 * Math.max(0, d[1]!)];

function fieldCube(n: number): Float32Array[] {
  return Array.from({ length: 6 }, (_, f) => {
    const face = new Float32Array(n * n * 4);
    for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) face.set(field(texelDirection(f, i, j, n)), (j * n + i) * 4);
    return face;
  });
}

const buffer = (b: Uint8Array) => b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;

describe('cube to equirect panorama', () => {
  it("follows three.js's equirectUv and matches the analytic field", () => {
    const n = 64;
    const w = 4 * n;
    const h = 2 * n;
    const pano = cubeToEquirect(fieldCube(n), n);
    let worst = 0;
    for (let j = 0; j < h; j++) {
      for (let i = 0; i < w; i++) {
        // Inverse of three.js's equirectUv (u = atan(z, x) / 2pi + 1/2, v = asin(y) / pi + 1/2),
        // row 0 at v = 1 (HDRLoader flips on upload).
        const u = (i + 0.5) / w;
        const v = 1 - (j + 0.5) / h;
        const y = Math.sin((v - 0.5) * Math.PI);
        const r = Math.sqrt(1 - y * y);
        const phi = (u - 0.5) * 2 * Math.PI;
        const want = field([r * Math.cos(phi), y, r * Math.sin(phi)]);
        for (let c = 0; c < 4; c++) worst = Math.max(worst, Math.abs(pano[(j * w + i) * 4 + c]! - want[c]!));
      }
    }
    // Bilinear reading between texel centres is exact for a function linear in the face
    // coordinates; this one is not (the direction is normalised), and at a face's edge
    // the read is clamped half a texel in: |grad| 0.5 x half a texel (pi / 4n rad) = 0.0061.
    expect(worst).toBeLessThan(0.0065);
  });
});

function randomPixels(w: number, h: number, seed: number): Float32Array {
  const rng = seeded(seed);
  const px = new Float32Array(w * h * 4);
  // Five decades of radiance, and exact zeros.
  for (let k = 0; k < px.length; k++) px[k] = k % 4 === 3 ? rng() : rng() < 0.05 ? 0 : 10 ** (rng() * 5 - 2);
  return px;
}

describe('Radiance .hdr', () => {
  it("reads back through three.js's HDRLoader within 2^-8 of each pixel's largest channel (after its 256/255 gain)", () => {
    const w = 37;
    const h = 11;
    const px = randomPixels(w, h, 7);
    const file = encodeRadianceHdr(px, w, h, { comments: ['a test'] });
    const loader = new HDRLoader();
    loader.setDataType(FloatType);
    const got = loader.parse(buffer(file)) as unknown as { width: number; height: number; data: Float32Array };
    expect([got.width, got.height]).toEqual([w, h]);
    let worst = 0;
    for (let p = 0; p < w * h; p++) {
      const max = Math.max(px[p * 4]!, px[p * 4 + 1]!, px[p * 4 + 2]!);
      for (let c = 0; c < 3; c++) {
        const err = Math.abs((got.data[p * 4 + c]! * 255) / 256 - px[p * 4 + c]!);
        worst = Math.max(worst, max > 0 ? err / max : err);
      }
    }
    expect(worst).toBeLessThanOrEqual(2 ** -8 * (1 + 1e-6));
    expect(worst).toBeGreaterThan(0); // not a lossless path by accident
  });
});

describe('OpenEXR', () => {
  it("reads back through three.js's EXRLoader within half precision, alpha included", async () => {
    const w = 29;
    const h = 13;
    const px = randomPixels(w, h, 11);
    const file = await encodeExr(px, w, h);
    const loader = new EXRLoader();
    loader.setDataType(FloatType);
    const got = loader.parse(buffer(file)) as unknown as { width: number; height: number; data: Float32Array };
    expect([got.width, got.height]).toEqual([w, h]);
    let worst = 0;
    for (let j = 0; j < h; j++) {
      for (let k = 0; k < w * 4; k++) {
        const want = px[j * w * 4 + k]!;
        // EXRLoader keeps three.js's row order: row 0 at the bottom.
        const v = got.data[(h - 1 - j) * w * 4 + k]!;
        worst = Math.max(worst, Math.abs(v - want) / Math.max(want, 2 ** -14));
      }
    }
    // binary16 rounding to nearest: half an ulp, 2^-11 of the value (normal range).
    expect(worst).toBeLessThanOrEqual(2 ** -11 * (1 + 1e-6));
  });
});

describe("the sidecar's SH9", () => {
  // The field above is linear per channel, L = a + b.d (R: b along x, G: y, B: -z), whose
  // irradiance is exact in SH9: E(n) = pi a + 2 pi / 3 b.n. Read by three.js's own
  // SphericalHarmonics3 (what a LightProbe shades with): a swapped axis, a missing solid
  // angle or another coefficient order would be off by tens of percent.
  it("lights a three.js LightProbe with the field's exact irradiance", () => {
    const n = 32;
    const faces = fieldCube(n);
    const snapshot: ProbeSnapshot = { probe: 0, centreMetres: [0, 0, 0], builds: 1, faceSize: n, radiance: faces, specular: [], specularRoughness: [], seenFraction: 1, meanCoverage: 1, exposure: { scale: 'measured', lastFrameSeconds: 0.01 } };
    const side = JSON.parse(JSON.stringify(sidecarOf(snapshot))) as ReturnType<typeof sidecarOf>;
    expect(side.sh9.coefficients).toHaveLength(27);
    const sh = new SphericalHarmonics3().fromArray(side.sh9.coefficients);
    const b = [[0.4, 0, 0], [0, 0.3, 0], [0, 0, -0.2]];
    let worst = 0;
    for (let k = 0; k < 200; k++) {
      const t = Math.acos(1 - (2 * (k + 0.5)) / 200);
      const p = k * Math.PI * (3 - Math.sqrt(5));
      const d = [Math.sin(t) * Math.cos(p), Math.cos(t), Math.sin(t) * Math.sin(p)];
      const e = sh.getIrradianceAt(new Vector3(d[0], d[1], d[2]), new Vector3());
      [e.x, e.y, e.z].forEach((v, c) => {
        const want = Math.PI * 0.5 + ((2 * Math.PI) / 3) * (b[c]![0]! * d[0]! + b[c]![1]! * d[1]! + b[c]![2]! * d[2]!);
        worst = Math.max(worst, Math.abs(v / want - 1));
      });
    }
    // Texel-centre sums of a linear field at 32 px, and three.js's 6-digit constants: 1e-3.
    expect(worst).toBeLessThan(1e-3);
  });
});

describe('KTX2 cube', () => {
  it('reads back with ktx-parse: RGBA16F, six faces, every level bit for bit', () => {
    const sizes = [8, 4, 2];
    const rng = seeded(3);
    // Values that are exact halves, so the round trip is exact.
    const levels = sizes.map((size) => ({ size, faces: Array.from({ length: 6 }, () => Float32Array.from({ length: size * size * 4 }, () => DataUtils.fromHalfFloat(DataUtils.toHalfFloat(rng() * 1000)))) }));
    const file = encodeKtx2Cube(levels, { 'lumicap.roughness': '[0,0.5,1]' });
    const c = readKtx2(file);
    expect(c.vkFormat).toBe(VK_FORMAT_R16G16B16A16_SFLOAT);
    expect([c.pixelWidth, c.pixelHeight, c.faceCount, c.levelCount, c.layerCount]).toEqual([8, 8, 6, 3, 0]);
    expect(new TextDecoder().decode(c.keyValue['lumicap.roughness'] as Uint8Array).replace(/\0$/, '')).toBe('[0,0.5,1]');
    levels.forEach((l, i) => {
      const halves = new Uint16Array(c.levels[i]!.levelData.slice().buffer);
      const texels = l.size * l.size * 4;
      l.faces.forEach((face, f) => {
        for (let k = 0; k < texels; k++) expect(DataUtils.fromHalfFloat(halves[f * texels + k]!)).toBe(face[k]);
      });
    });
  });

  it('refuses levels that are not a mip chain', () => {
    const face = (n: number) => Array.from({ length: 6 }, () => new Float32Array(n * n * 4));
    expect(() => encodeKtx2Cube([{ size: 8, faces: face(8) }, { size: 8, faces: face(8) }])).toThrow(/level 1 is 8 texels, a mip chain needs 4/);
  });
});

describe('float to half', () => {
  it('is the nearest half (ties to even), against a search over the neighbouring halves', () => {
    const rng = seeded(5);
    for (let n = 0; n < 20000; n++) {
      const v = (rng() < 0.5 ? -1 : 1) * 2 ** (rng() * 40 - 26);
      const h = floatToHalf(v);
      const err = Math.abs(halfToFloat(h) - Math.fround(v));
      for (const other of [h - 1, h + 1]) {
        if ((other & 0x7fff) > 0x7bff || other < 0) continue;
        const e2 = Math.abs(halfToFloat(other) - Math.fround(v));
        expect(err < e2 || (err === e2 && (h & 1) === 0)).toBe(true);
      }
    }
    expect(floatToHalf(1e9)).toBe(0x7bff); // clamped to HALF_MAX, not infinity
    expect(halfToFloat(floatToHalf(2 ** -24))).toBe(2 ** -24);
  });

  it('converts every half by table exactly as halfToFloat does (all 65536 bit patterns)', () => {
    const all = Uint16Array.from({ length: 65536 }, (_, h) => h);
    const out = halvesToFloats(all, new Float32Array(65536));
    let mismatches = 0;
    for (let h = 0; h < 65536; h++) {
      const want = halfToFloat(h);
      if (!(Object.is(out[h], want) || (Number.isNaN(want) && Number.isNaN(out[h]!)))) mismatches++;
    }
    expect(mismatches).toBe(0); // -0 stays -0 (Object.is), NaN stays NaN
    expect(() => halvesToFloats(all, new Float32Array(3))).toThrow(/65536 halves into 3 floats/);
  });
});
