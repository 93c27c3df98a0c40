// The object's shadow on the floor (render/groundShadow.ts) against references worked out
// here: a sphere of radius R resting on the floor (the app's placement: 0.35 m tall),
//   - under a uniform sky: the floor's unblocked share of irradiance is exactly 1 - F,
//     F = (R / D)^2 cos(theta) = R^3 / D^3 (the point-to-sphere form factor, D the distance
//     to the sphere's centre); and, with the shadow's own 32 cells, the same sum done by
//     ray-sphere intersection on the CPU;
//   - under a sun alone: inside the sphere's shadow (the ray to the sun meets it) nothing
//     is left but what the residual keeps of the sun; outside, everything;
//   - drawn: the displayed floor is the background times q^(1/2.2).
import { type Page, expect, test } from '@playwright/test';
import { GROUND_SHADOW_DISPLAY_GAMMA, groundShadowDirections } from '../web/src/common/groundShadow';
import { COMPACT_SOURCE_THRESHOLD_OVER_MEAN } from '../web/src/common/compactSources';
import { directionToTexel, faceSolidAngles } from '../web/src/common/cubeMath';
import { openLab } from './helpers/lab';

const SIZE = 64; // the lighting's cube face
const HEIGHT = 0.35; // OBJECT_HEIGHT_METRES: the sphere's diameter once placed
const R = HEIGHT / 2;

interface ShadowRun {
  ratio: number[];
  px: number;
  centre: number[];
  halfSide: number;
  lights: number[];
  updates: number[];
  drawn: number[] | null;
  drawPx: number;
  /** The grey's 8-bit code as cleared. */
  background: number;
}

/** faces: 6 RGBA float faces (base64) of the lighting's radiance. */
async function runShadow(page: Page, faces: string[], draw: boolean): Promise<ShadowRun> {
  return page.evaluate(
    async ({ faces, size, draw }) => {
      const { gl, gpu, blocks: lab } = window.lumicapLab!;
      const dec = (s: string) => new Float32Array(Uint8Array.from(atob(s), (c) => c.charCodeAt(0)).buffer);
      const radiance = lab.createCubeTarget(gl, size, gl.RGBA16F, 'radiance', Math.log2(size) + 1);
      lab.uploadCubeFaces(gl, radiance, faces.map(dec));
      const ibl = new lab.IblProcessor(gpu);
      const lighting = ibl.process(radiance, null);
      const objects = new lab.ObjectRenderer(gpu);
      const model = lab.sphereScene([{ center: [0, 0, 0], radius: 1, baseColor: [0.5, 0.5, 0.5], metallic: 0, roughness: 0.5 }]);
      await objects.setModel(model);
      const bounds = { min: model.boundsMin, max: model.boundsMax };
      const caster = { objects, worldFromObject: lab.standingTransform(bounds, [0, 0, 0]), bounds, floorY: 0 };
      const shadow = new lab.GroundShadow(gpu);
      const updates: number[] = [];
      shadow.update(caster, lighting);
      updates.push(shadow.updates);
      shadow.update(caster, lighting); // nothing changed: nothing made again
      updates.push(shadow.updates);
      ibl.process(radiance, lighting); // the lighting made again (a rebuild): made again
      shadow.update(caster, lighting);
      updates.push(shadow.updates);
      const f = shadow.floorRatio;
      const ratio = new Float32Array(f.px * f.px * 4);
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, f.framebuffer);
      gl.readPixels(0, 0, f.px, f.px, gl.RGBA, gl.FLOAT, ratio);
      const lights = new Float32Array(8 * 2 * 4);
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, lighting.sources.framebuffer);
      gl.readPixels(0, 0, 8, 2, gl.RGBA, gl.FLOAT, lights);
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
      // Drawn over a grey background from straight above: clip = (x / h, z / h), the square's
      // own extent, so pixel (u, v) of a px x px target sits at the ratio texture's (u, v).
      let drawn: number[] | null = null;
      let background = 0;
      const drawPx = f.px;
      if (draw) {
        const { renderbuffer, framebuffer } = lab.createRenderbufferTarget(gl, drawPx, drawPx, gl.RGBA8);
        gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
        gl.viewport(0, 0, drawPx, drawPx);
        gl.clearColor(0.5, 0.5, 0.5, 1);
        gl.clear(gl.COLOR_BUFFER_BIT);
        const grey = new Uint8Array(4);
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, grey);
        background = grey[0]!;
        const h = f.halfSide;
        const c = f.centre;
        const clip = new Float32Array([1 / h, 0, 0, 0, 0, 0, 0, 0, 0, 1 / h, 0, 0, -c[0]! / h, -c[2]! / h, 0.5, 1]);
        shadow.draw(clip);
        const px = new Uint8Array(drawPx * drawPx * 4);
        gl.readPixels(0, 0, drawPx, drawPx, gl.RGBA, gl.UNSIGNED_BYTE, px);
        gl.bindFramebuffer(gl.FRAMEBUFFER, null);
        gl.deleteFramebuffer(framebuffer);
        gl.deleteRenderbuffer(renderbuffer);
        drawn = Array.from(px);
      }
      shadow.dispose();
      objects.dispose();
      ibl.release(lighting);
      ibl.dispose();
      lab.disposeTarget(gl, radiance);
      return { ratio: Array.from(ratio), px: f.px, centre: [...f.centre], halfSide: f.halfSide, lights: Array.from(lights), updates, drawn, drawPx, background };
    },
    { faces, size: SIZE, draw },
  );
}

const b64 = (faces: Float32Array[]) => faces.map((f) => Buffer.from(f.buffer).toString('base64'));
const uniformFaces = (value: number) => Array.from({ length: 6 }, () => Float32Array.from({ length: SIZE * SIZE * 4 }, (_, k) => (k % 4 === 3 ? 1 : value)));

/** The floor point of ratio texel (i, j): u along +x, v along +z (groundShadowRatio.frag). */
const floorPoint = (r: ShadowRun, i: number, j: number) => [r.centre[0]! + ((2 * (i + 0.5)) / r.px - 1) * r.halfSide, 0, r.centre[2]! + ((2 * (j + 0.5)) / r.px - 1) * r.halfSide];

/** Does the ray p + t l (t > 0) meet the sphere of radius R centred at (0, R, 0)? */
function hitsSphere(p: number[], l: readonly number[]): boolean {
  const o = [p[0]!, p[1]! - R, p[2]!];
  const b = o[0]! * l[0]! + o[1]! * l[1]! + o[2]! * l[2]!;
  const c = o[0]! ** 2 + o[1]! ** 2 + o[2]! ** 2 - R * R;
  const disc = b * b - c;
  return disc > 0 && -b - Math.sqrt(disc) > 0;
}

/** Distance of p's ray along l from the sphere's silhouette (metres; > 0 outside): to skip texels at a shadow's edge. */
function silhouetteDistance(p: number[], l: readonly number[]): number {
  const o = [p[0]!, p[1]! - R, p[2]!];
  const t = -(o[0]! * l[0]! + o[1]! * l[1]! + o[2]! * l[2]!);
  if (t <= 0) return Infinity; // the sphere is behind the ray
  const closest = Math.hypot(o[0]! + t * l[0]!, o[1]! + t * l[1]!, o[2]! + t * l[2]!);
  return closest - R;
}

test('under a uniform sky the floor keeps 1 - F of its irradiance (the point-to-sphere form factor); the 32 cells as the CPU sums them', async ({ page }) => {
  test.setTimeout(180000);
  await openLab(page);
  const r = await runShadow(page, b64(uniformFaces(1)), false);
  // Made once for a still scene and lighting, again after the lighting's rebuild.
  expect(r.updates).toEqual([1, 1, 2]);
  expect(r.lights[3]!, 'a uniform sky has no compact source').toBeLessThan(0);
  const cells = groundShadowDirections();
  const cellWeight = cells.map((l) => l[1]);
  const total = cellWeight.reduce((a, b) => a + b, 0);
  let sqExact = 0;
  let sqCells = 0;
  let sqCellsExact = 0;
  let worstCells = 0;
  let n = 0;
  for (let j = 0; j < r.px; j++) for (let i = 0; i < r.px; i++) {
    const p = floorPoint(r, i, j);
    const d = Math.hypot(p[0]!, R, p[2]!);
    if (Math.hypot(p[0]!, p[2]!) > 4 * R) continue; // where the sphere blocks anything worth measuring (F < 1.5%)
    const gpu = r.ratio[(j * r.px + i) * 4]!;
    const exact = 1 - (R / d) ** 3;
    const cpu = cells.reduce((s, l, k) => s + (hitsSphere(p, l) ? 0 : cellWeight[k]!), 0) / total;
    sqExact += (gpu - exact) ** 2;
    sqCells += (gpu - cpu) ** 2;
    sqCellsExact += (cpu - exact) ** 2;
    worstCells = Math.max(worstCells, Math.abs(gpu - cpu));
    n++;
  }
  const rms = (s: number) => Math.sqrt(s / n);
  console.log(`uniform sky, ${n} floor texels within 4 R: GPU vs 1 - F rms ${rms(sqExact).toFixed(4)}; GPU vs the CPU's 32 cells rms ${rms(sqCells).toFixed(4)} (worst ${worstCells.toFixed(3)}); the 32 cells vs 1 - F rms ${rms(sqCellsExact).toFixed(4)}`);
  // The shadow maps against ray casting in the same 32 directions: they differ only on a
  // cell's shadow edge (128-texel maps, 2 x 2 filtering), where a texel takes part of a
  // cell's weight (the largest is cos(theta) / sum = 1/16), two where two edges cross.
  expect(rms(sqCells)).toBeLessThan(0.01);
  expect(worstCells).toBeLessThan(0.13);
  // The 32 cells against the exact integral: the sampling's own error (a cell is 11 degrees across).
  expect(rms(sqExact)).toBeLessThan(0.03);
  // The contact point is almost fully occluded, a point 3 R away barely.
  const at = (x: number) => r.ratio[(Math.floor(r.px / 2) * r.px + Math.floor(((x - r.centre[0]! + r.halfSide) / (2 * r.halfSide)) * r.px)) * 4]!;
  expect(at(0)).toBeLessThan(0.25);
  expect(at(3 * R)).toBeGreaterThan(0.9); // 1 - F = 0.968
});

test("under a sun alone the floor is dark exactly where the sphere hides the sun, and the display is darkened by q^(1/2.2)", async ({ page }) => {
  test.setTimeout(180000);
  await openLab(page);
  // A 2 x 2-texel sun at 38 degrees elevation on a black sky.
  const toSun = [0.7, 0.6, 0.3].map((v, _, a) => v / Math.hypot(...a));
  const faces = uniformFaces(0);
  const { face, i: si, j: sj } = directionToTexel(toSun, SIZE);
  const sunTexels: Array<[number, number]> = [];
  for (let j = sj; j < sj + 2; j++) for (let i = si; i < si + 2; i++) sunTexels.push([i, j]);
  for (const [i, j] of sunTexels) faces[face]!.set([3000, 3000, 3000, 1], (j * SIZE + i) * 4);
  const r = await runShadow(page, b64(faces), true);
  const power = r.lights[0]!;
  const dir = r.lights.slice(32, 35);
  expect(r.lights[3]!, 'one compact source').toBeGreaterThanOrEqual(0);
  expect(r.lights[7]!, 'only one').toBeLessThan(0);
  // What the residual keeps of the sun: its texels clamped to 64 x the map's mean, shadowed
  // from the cells' directions instead of the sun's.
  const omega = faceSolidAngles(SIZE);
  const sunEnergy = sunTexels.reduce((s, [i, j]) => s + 3000 * omega[j * SIZE + i]!, 0);
  const kept = (sunTexels.reduce((s, [i, j]) => s + omega[j * SIZE + i]!, 0) * COMPACT_SOURCE_THRESHOLD_OVER_MEAN * sunEnergy) / (4 * Math.PI) / sunEnergy;
  let inside = 0;
  let outside = 0;
  let worstInside = 0;
  let worstOutside = 1;
  const edge = 2 * (2 * r.halfSide) / r.px; // two floor texels
  for (let j = 0; j < r.px; j++) for (let i = 0; i < r.px; i++) {
    const p = floorPoint(r, i, j);
    const q = r.ratio[(j * r.px + i) * 4]!;
    const s = silhouetteDistance(p, dir);
    if (Math.abs(s) < edge * dir[1]!) continue; // on the shadow's edge (a floor texel across the light is this far)
    if (hitsSphere(p, dir)) {
      inside++;
      worstInside = Math.max(worstInside, q);
    } else {
      outside++;
      worstOutside = Math.min(worstOutside, q);
    }
  }
  console.log(`sun (power ${power.toFixed(3)}, the residual keeps ${(100 * kept).toFixed(2)}%): ${inside} floor texels in its shadow, worst ratio ${worstInside.toFixed(4)}; ${outside} outside, worst ${worstOutside.toFixed(4)}`);
  // Its shadow is an ellipse of area pi R^2 / sin(elevation): some 490 texels at this size.
  expect(inside).toBeGreaterThan(200);
  // The cells read the residual's mip at their centres, so the clamped texels count once
  // or up to about twice (by the cells whose centres share their mip texel): 2 x kept.
  expect(worstInside).toBeLessThan(2 * kept + 0.01);
  expect(worstOutside).toBeGreaterThan(1 - 2 * kept - 0.01);
  // Drawn: the background times q^(1/gamma), at texels away from the shadow's edge and from
  // the square's fading rim, pixel (u, v) at ratio texel (u, v) (8-bit target: 1.5 codes).
  let worstDraw = 0;
  for (let v = 0; v < r.drawPx; v++) for (let u = 0; u < r.drawPx; u++) {
    const x = (2 * (u + 0.5)) / r.drawPx - 1;
    const z = (2 * (v + 0.5)) / r.drawPx - 1;
    if (Math.max(Math.abs(x), Math.abs(z)) > 0.7) continue;
    const [i, j] = [u, v];
    const p = floorPoint(r, i, j);
    if (Math.abs(silhouetteDistance(p, dir)) < 2 * edge * dir[1]!) continue;
    const q = r.ratio[(j * r.px + i) * 4]!;
    worstDraw = Math.max(worstDraw, Math.abs(r.drawn![(v * r.drawPx + u) * 4]! - r.background * q ** (1 / GROUND_SHADOW_DISPLAY_GAMMA)));
  }
  console.log(`drawn over grey ${r.background}: worst ${worstDraw.toFixed(2)} codes from background x q^(1/${GROUND_SHADOW_DISPLAY_GAMMA})`);
  expect(worstDraw).toBeLessThan(1.5);
});
