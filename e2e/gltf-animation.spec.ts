// glTF animation (issue #20): skins, morph targets and TRS channels posed by lumicap's
// GltfAnimator (web/src/render/gltfAnimation.ts) against three.js's AnimationMixer on the
// same file at the same time (web/src/lab/animationPoses.ts): every vertex in scene
// space, before placement.
//
// Bound: 1e-4 of the model's size (the largest extent of its rest vertices). Both sides
// compose the same matrices in a different order and precision and interpolate rotations
// with different slerp formulas (three.js's slerpFlat): measured 0 to 2e-7 of the size.
// Negative control: three.js's pose a little later (past the next keyframe) must be more
// than 10x the bound away, so the test sees the motion.
import { expect, test } from '@playwright/test';
import { openLab } from './helpers/lab';

const BOUND = 1e-4;
const D = 'data/models/';

interface Case {
  file: string;
  feature: string;
  clips: number[];
  seconds: number[];
  /** The negative control's time offset, seconds. */
  later: number;
  /** A looser bound for a file outside the spec, and why. */
  bound?: { value: number; why: string };
}

const CASES: Case[] = [
  { file: 'CesiumMan/glTF_Binary/CesiumMan.glb', feature: 'skin, 19 joints', clips: [0], seconds: [0.5, 1.37], later: 0.1 },
  { file: 'Fox/glTF/Fox.gltf', feature: 'skin, 24 joints, 3 clips', clips: [0, 1, 2], seconds: [0.5], later: 0.1 },
  {
    file: 'assimp/simple_skin/simple_skin.gltf', feature: 'skin, 2 joints', clips: [0], seconds: [0.5], later: 0.1,
    // Its rotation keys are (0, 0, 0.707, 0.707), of length 0.99985, not unit as glTF
    // requires: lumicap normalises the interpolated rotation, three.js does not, which
    // moves the tip by 2e-4 of the size.
    bound: { value: 1e-3, why: 'non-unit rotation keyframes (|q| = 0.99985)' },
  },
  { file: 'KhronosSampleModels/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf', feature: 'morph target weights', clips: [0], seconds: [0.5, 1.1], later: 0.1 },
  // One clip per node: STEP, LINEAR and CUBICSPLINE on scale, rotation and translation.
  { file: 'InterpolationTest/glTF/InterpolationTest.gltf', feature: 'TRS channels: STEP, LINEAR and CUBICSPLINE', clips: [0, 1, 2, 3, 4, 5, 6, 7, 8], seconds: [0.6, 1.0], later: 0.3 },
];

type Compared = { error: number; control: number; size: number; vertices: number; primitives: number; clips: string[] };

for (const c of CASES) {
  test(`glTF animation: ${c.file} (${c.feature}) matches three.js's AnimationMixer`, async ({ page }) => {
    test.setTimeout(120000);
    await openLab(page);
    const bound = c.bound?.value ?? BOUND;
    for (const clip of c.clips) for (const seconds of c.seconds) {
      const r: Compared = await page.evaluate(
        async ({ url, clip, seconds, later }) => {
          const { core, blocks } = window.lumicapLab!;
          const m = await blocks.loadAnimationPoses();
          const own = await m.posedWithLumicap(core, url, clip, seconds);
          const three = await m.posedWithThree(url, clip, seconds);
          const afterwards = await m.posedWithThree(url, clip, seconds + later);
          const rest = await m.posedWithLumicap(core, url, clip, 0);
          let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
          for (const p of rest.primitives) for (let i = 0; i < p.length; i++) (lo[i % 3] = Math.min(lo[i % 3]!, p[i]!)), (hi[i % 3] = Math.max(hi[i % 3]!, p[i]!));
          const size = Math.max(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!);
          // Primitives are matched by vertex count and least error (the two traverse
          // sibling nodes in different orders); vertices within one keep the file's order.
          const maxError = (a: Float32Array, b: Float32Array) => {
            let e = 0;
            for (let i = 0; i < a.length; i++) e = Math.max(e, Math.abs(a[i]! - b[i]!));
            return e;
          };
          const match = (theirs: Float32Array[]) => {
            const free = theirs.map(() => true);
            let worst = 0;
            for (const p of own.primitives) {
              let best = Infinity, bi = -1;
              theirs.forEach((q, j) => {
                if (!free[j] || q.length !== p.length) return;
                const e = maxError(p, q);
                if (e < best) (best = e), (bi = j);
              });
              if (bi < 0) return Infinity;
              free[bi] = false;
              worst = Math.max(worst, best);
            }
            return worst;
          };
          return { error: match(three.primitives), control: match(afterwards.primitives), size, vertices: own.primitives.reduce((n, p) => n + p.length / 3, 0), primitives: own.primitives.length, clips: own.clips };
        },
        { url: D + c.file, clip, seconds, later: c.later },
      );
      console.log(`${c.file} clip ${clip} (${r.clips[clip]}) at ${seconds} s: ${r.primitives} primitives, ${r.vertices} vertices; max error ${(r.error / r.size).toExponential(2)} of the size ${r.size.toFixed(3)}; three.js ${c.later} s later: ${(r.control / r.size).toExponential(2)}${c.bound ? `; bound ${bound}: ${c.bound.why}` : ''}`);
      expect(r.error / r.size).toBeLessThan(bound);
      expect(r.control / r.size).toBeGreaterThan(10 * bound);
    }
  });
}

// The posed model drawn: ObjectRenderer.setPose (skinned vertices uploaded per frame)
// against three.js drawing its AnimationMixer's pose, object pixels (as the glTF corpus:
// -30 dB, 20 log10(rms / 255)); the negative control is lumicap's rest pose against
// three.js's pose, which must fall outside the bound.
test('glTF animation: a skinned model posed at 0.5 s renders as three.js draws it', async ({ page }) => {
  test.setTimeout(180000);
  await openLab(page);
  const r = await page.evaluate(async (url) => {
    const { gl, gpu, core, blocks } = window.lumicapLab!;
    const m = await blocks.loadModelRenders();
    const pano = blocks.decodeHdr(new Uint8Array(await (await fetch('data/hdri/lebombo_1k.hdr')).arrayBuffer()));
    const at = { clip: 2, seconds: 0.5 };
    const posed = await m.renderWithLumicap(gl, gpu, core, url, pano, undefined, at);
    const rest = await m.renderWithLumicap(gl, gpu, core, url, pano);
    const three = await m.renderWithThree(url, pano, undefined, at);
    return { posed: blocks.objectRmsDb(posed.rgba, three), rest: blocks.objectRmsDb(rest.rgba, three) };
  }, `${D}Fox/glTF/Fox.gltf`);
  console.log(`Fox running at 0.5 s: lumicap vs three.js ${r.posed.db.toFixed(1)} dB over ${r.posed.pixels} pixels; lumicap's rest pose vs three.js's pose ${r.rest.db.toFixed(1)} dB`);
  expect(r.posed.db).toBeLessThan(-30);
  expect(r.rest.db).toBeGreaterThan(-30);
});

// The page: an animated model shows its player, which pauses and plays the loop.
test('the page plays an animated model and pauses it', async ({ page }) => {
  test.setTimeout(120000);
  await page.goto(`/?autoplay=0&model=${D}Fox/glTF/Fox.gltf`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const button = page.locator('#model-animation');
  await expect(button).toHaveText('Pause animation “Survey”');
  expect((await page.evaluate(() => window.lumicap!.state().model))?.animation).toEqual({ clip: 'Survey', playing: true });
  await button.click();
  await expect(button).toHaveText('Play animation “Survey”');
  expect((await page.evaluate(() => window.lumicap!.state().model))?.animation).toEqual({ clip: 'Survey', playing: false });
  // A model without animation has no player.
  await page.locator('#model-file').setInputFiles([`build/web/${D}KhronosSampleModels/Duck/glTF_Binary/Duck.glb`]);
  await expect(page.locator('#model-status')).toHaveText('Duck.glb');
  await expect(button).toBeHidden();
});
