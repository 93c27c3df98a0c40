// Compact bright sources (common/compactSources.ts) as the app finds them on the GPU, against
// the CPU reference (web/src/ibl/reference/compactSourcesReference.ts) on real panoramas
// and on synthetic cubes with a known source: the lights (tile, power, direction,
// spread), their GPU copy into the shading's uniform buffer, and the residual; a map with
// nothing above the threshold, or only an extended bright region, is left unchanged
// exactly. The accuracy of shading with the lights is e2e/ibl.spec.ts's prefilter check.
import { expect, test } from '@playwright/test';
import { COMPACT_SOURCE_COUNT, COMPACT_SOURCE_THRESHOLD_OVER_MEAN, shadingSpread } from '../web/src/common/compactSources';
import { faceSolidAngles, texelDirection } from '../web/src/common/cubeMath';
import { luminance } from '../web/src/common/luminance';
import { compactSourcesReference } from '../web/src/ibl/reference/compactSourcesReference';
import { decodeFaces } from './helpers/cubeReadback';
import { openLab } from './helpers/lab';

const SIZE = 128;

interface GpuSources {
  radiance: string[];
  residual: string[] | null;
  lights: string;
  buffer: string;
  mirrorIsRadiance: boolean;
}

/** Runs the app's IBL on a panorama's cube or on given faces; reads the lights, their uniform buffer and the residual. */
async function gpuSources(page: import('@playwright/test').Page, input: { panorama?: string; faces?: string[] }, mode: 'lights' | 'off' = 'lights'): Promise<GpuSources> {
  await openLab(page);
  return page.evaluate(
    async ({ input, size, mode, count }) => {
      const { gl, gpu, blocks: lab } = window.lumicapLab!;
      const enc = lab.floatsToBase64;
      const dec = (s: string) => {
        const b = Uint8Array.from(atob(s), (c) => c.charCodeAt(0));
        return new Float32Array(b.buffer);
      };
      const radiance = lab.createCubeTarget(gl, size, gl.RGBA16F, 'radiance', Math.log2(size) + 1);
      if (input.panorama) {
        const pano = lab.decodeHdr(new Uint8Array(await (await fetch(`data/hdri/${input.panorama}`)).arrayBuffer()));
        new lab.EquirectToCubePass(gpu, pano).run(radiance);
      } else {
        lab.uploadCubeFaces(gl, radiance, input.faces!.map(dec));
      }
      const ibl = new lab.IblProcessor(gpu, undefined, mode);
      const lighting = ibl.process(radiance, null);
      const lights = new Float32Array(count * 2 * 4);
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, lighting.sources.framebuffer);
      gl.readPixels(0, 0, count, 2, gl.RGBA, gl.FLOAT, lights);
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
      const buffer = new Float32Array(count * 2 * 4);
      gl.bindBuffer(gl.COPY_READ_BUFFER, lighting.sources.buffer);
      gl.getBufferSubData(gl.COPY_READ_BUFFER, 0, buffer);
      gl.bindBuffer(gl.COPY_READ_BUFFER, null);
      const faces = (t: WebGLTexture) => [0, 1, 2, 3, 4, 5].map((f) => enc(lab.readCubeLevel(gl, t, f, 0, size)));
      const out = {
        radiance: faces(radiance.texture),
        residual: lighting.residual ? faces(lighting.residual.texture) : null,
        lights: enc(lights),
        buffer: enc(buffer),
        mirrorIsRadiance: lighting.mirror === radiance.texture,
      };
      ibl.release(lighting);
      ibl.dispose();
      lab.disposeTarget(gl, radiance);
      return out;
    },
    { input, size: SIZE, mode, count: COMPACT_SOURCE_COUNT },
  );
}

function lightsOf(b64: string) {
  const v = decodeFaces([b64])[0]!;
  const out: Array<{ power: number[]; tile: number; direction: number[]; spread: number }> = [];
  for (let k = 0; k < COMPACT_SOURCE_COUNT; k++) {
    const p = v.slice(4 * k, 4 * k + 4);
    const s = v.slice(4 * (COMPACT_SOURCE_COUNT + k), 4 * (COMPACT_SOURCE_COUNT + k) + 4);
    if (p[3]! < 0) break;
    out.push({ power: [p[0]!, p[1]!, p[2]!], tile: p[3]!, direction: [s[0]!, s[1]!, s[2]!], spread: s[3]! });
  }
  return out;
}

const angleDeg = (a: readonly number[], b: readonly number[]) => (Math.acos(Math.min(1, a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!)) * 180) / Math.PI;

/** Largest difference of two face sets relative to max(1, |want|) over RGB. */
function worstFaceDifference(got: Float32Array[], want: Float32Array[]): number {
  let worst = 0;
  for (let f = 0; f < 6; f++) for (let k = 0; k < got[f]!.length; k++) if (k % 4 !== 3) worst = Math.max(worst, Math.abs(got[f]![k]! - want[f]![k]!) / Math.max(1, Math.abs(want[f]![k]!)));
  return worst;
}

// Tolerances: power and direction differ from the CPU's by the GPU's differential texel
// solid angle against the exact one (under 0.1% at 128 px) and float32 sums (venice's
// sun, near a tile's corner: 0.016 deg); the
// residual is stored in half floats (relative step 1e-3); the threshold comes from the
// 1-px mip in half floats, so a texel within 0.2% of it may fall either way (none of the
// sources' texels does).
for (const panorama of ['rooitou_park_1k.hdr', 'venice_sunset_1k.hdr', 'lebombo_1k.hdr', 'kiara_1_dawn_1k.hdr']) {
  test(`compact sources on the GPU match the CPU reference (${panorama})`, async ({ page }) => {
    test.setTimeout(180000);
    const r = await gpuSources(page, { panorama });
    const radiance = decodeFaces(r.radiance);
    const cpu = compactSourcesReference(radiance, SIZE);
    const gpu = lightsOf(r.lights);
    expect(r.buffer).toBe(r.lights); // the uniform buffer holds exactly the select pass's output
    console.log(`${panorama}: threshold ${cpu.threshold.toFixed(2)}, lights (GPU) ${gpu.map((l) => `tile ${l.tile} power ${luminance(l.power[0]!, l.power[1]!, l.power[2]!).toFixed(3)} spread ${((l.spread * 180) / Math.PI).toFixed(3)} deg`).join('; ') || 'none'}`);
    expect(gpu.length).toBe(cpu.lights.length);
    gpu.forEach((l, k) => {
      const c = cpu.lights[k]!;
      expect(l.tile).toBe(c.tile);
      for (let q = 0; q < 3; q++) expect(Math.abs(l.power[q]! / c.power[q]! - 1)).toBeLessThan(2e-3);
      expect(angleDeg(l.direction, c.direction)).toBeLessThan(0.05); // 7% of a texel (0.7 deg)
      expect(Math.abs(l.spread - c.spread)).toBeLessThan(2e-4);
    });
    const residual = decodeFaces(r.residual!);
    expect(worstFaceDifference(residual, cpu.residual)).toBeLessThan(2e-3);
    if (cpu.lights.length === 0) expect(r.residual).toEqual(r.radiance); // nothing taken out: the same bits
    // The sun scenes have their sun as a light; the sunless ones have none.
    expect(cpu.lights.length > 0).toBe(panorama.startsWith('rooitou') || panorama.startsWith('venice'));
  });
}

test('a known compact source on a uniform sky is recovered; an extended one is left in the map; off takes nothing out', async ({ page }) => {
  test.setTimeout(180000);
  const omega = faceSolidAngles(SIZE);
  const sky = [0.5, 0.6, 0.8];
  const make = (block: number, radiance: number) => {
    const faces = Array.from({ length: 6 }, () => {
      const f = new Float32Array(SIZE * SIZE * 4);
      for (let t = 0; t < SIZE * SIZE; t++) f.set([...sky, 1], 4 * t);
      return f;
    });
    // A block x block source on +Y (face 2) at texels 70.., 40.. (inside one 16-texel tile).
    const texels: Array<[number, number]> = [];
    for (let j = 40; j < 40 + block; j++) for (let i = 66; i < 66 + block; i++) texels.push([i, j]);
    for (const [i, j] of texels) faces[2]!.set([radiance, radiance * 0.9, radiance * 0.7, 1], (j * SIZE + i) * 4);
    return { faces, texels };
  };
  const b64 = (faces: Float32Array[]) => faces.map((f) => Buffer.from(f.buffer).toString('base64'));

  // 1. A 2 x 2-texel source of 3e4 (a sun's order over its sky).
  const { faces, texels } = make(2, 3e4);
  const r = await gpuSources(page, { faces: b64(faces) });
  const lights = lightsOf(r.lights);
  let energy = 0;
  for (const f of faces) for (let t = 0; t < SIZE * SIZE; t++) energy += luminance(f[4 * t]!, f[4 * t + 1]!, f[4 * t + 2]!) * omega[t]!;
  const threshold = (COMPACT_SOURCE_THRESHOLD_OVER_MEAN * energy) / (4 * Math.PI);
  const lum = luminance(3e4, 2.7e4, 2.1e4);
  const want = [0, 0, 0];
  const centroid = [0, 0, 0];
  for (const [i, j] of texels) {
    const o = omega[j * SIZE + i]!;
    const d = texelDirection(2, i, j, SIZE);
    [3e4, 2.7e4, 2.1e4].forEach((v, q) => (want[q]! += v * (1 - threshold / lum) * o));
    for (let q = 0; q < 3; q++) centroid[q]! += d[q]! * o;
  }
  const n = Math.hypot(centroid[0]!, centroid[1]!, centroid[2]!);
  console.log(`known source: ${lights.length} light(s), power ${lights[0]?.power.map((v) => v.toFixed(4)).join(' ')} (injected excess ${want.map((v) => v.toFixed(4)).join(' ')}), direction off by ${lights[0] ? angleDeg(lights[0].direction, centroid.map((v) => v / n)).toFixed(4) : '-'} deg`);
  expect(lights.length).toBe(1);
  for (let q = 0; q < 3; q++) expect(Math.abs(lights[0]!.power[q]! / want[q]! - 1)).toBeLessThan(2e-3);
  expect(angleDeg(lights[0]!.direction, centroid.map((v) => v / n))).toBeLessThan(0.01);
  // Four texels about 15 mrad apart near the face's middle: over the centres an rms spread
  // of sqrt(2) x half the spacing (0.71 texel); shading's adds the bilinear footprint, a
  // third of a texel's solid angle (common/compactSources.ts, shadingSpread): 0.88 texel.
  const weightSum = texels.reduce((a, [i, j]) => a + omega[j * SIZE + i]!, 0);
  const centreSpread = Math.sqrt(2 * (1 - n / weightSum));
  const shading = shadingSpread(centreSpread, centroid.map((v) => v / n), SIZE);
  console.log(`known source: spread ${((lights[0]!.spread * SIZE) / 2).toFixed(3)} texel (over centres ${((centreSpread * SIZE) / 2).toFixed(3)}, with the footprint ${((shading * SIZE) / 2).toFixed(3)})`);
  expect(Math.abs(lights[0]!.spread / shading - 1)).toBeLessThan(2e-3);
  const residual = decodeFaces(r.residual!);
  for (const [i, j] of texels) {
    const k = (j * SIZE + i) * 4;
    expect(Math.abs(luminance(residual[2]![k]!, residual[2]![k + 1]!, residual[2]![k + 2]!) / threshold - 1)).toBeLessThan(2e-3);
    expect(Math.abs(residual[2]![k + 2]! / residual[2]![k]! - 0.7)).toBeLessThan(2e-3); // the hue is kept
  }
  // 2. The same power spread over 12 x 12 texels: too wide to be one lobe, left in the map.
  const wide = make(12, (3e4 * 4) / 144);
  const w = await gpuSources(page, { faces: b64(wide.faces) });
  expect(lightsOf(w.lights).length).toBe(0);
  expect(w.residual).toEqual(w.radiance);
  // 3. Sources off: no lights, the mirror is the radiance itself.
  const off = await gpuSources(page, { faces: b64(faces) }, 'off');
  expect(lightsOf(off.lights).length).toBe(0);
  expect(off.residual).toBeNull();
  expect(off.mirrorIsRadiance).toBe(true);
});
