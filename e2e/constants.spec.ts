// Constants defined once: the cube-face table is written in TypeScript (common/cubeFaces.ts),
// injected into every shader, and kept in the C++ core; the three are evaluated on the
// same face points and must agree. Vertex attribute locations and glTF alpha modes reach
// the shaders as defines (a mismatch would not compile or would draw nothing).
import { expect, test } from '@playwright/test';
import { cubeFaceDirection } from '../web/src/common/cubeMath';
import { levelRoughness, specularLod } from '../web/src/common/specularLod';
import { openLab } from './helpers/lab';

const N = 8;

test('the cube-face mapping is the same in GLSL, TypeScript and the wasm core', async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate((n) => {
    const { gpu, core, blocks: lab } = window.lumicapLab!;
    const pass = new lab.CubeFaceProbePass(gpu);
    const glsl = Array.from(pass.run(n));
    pass.dispose();
    const wasm: number[][] = [];
    for (let f = 0; f < 6; f++) for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) wasm.push(core.cubeFaceDirection(f, (2 * i + 1) / n - 1, (2 * j + 1) / n - 1));
    return { glsl, wasm };
  }, N);
  // Worst difference of each copy against TypeScript's face (f + shift) % 6: shift 0 is the
  // test, shift 1 shows the comparison can fail (a neighbouring face is far off).
  const worst = (shift: number) => {
    let glsl = 0;
    let wasm = 0;
    let k = 0;
    for (let f = 0; f < 6; f++) {
      for (let j = 0; j < N; j++) {
        for (let i = 0; i < N; i++, k++) {
          const ts = cubeFaceDirection((f + shift) % 6, (2 * i + 1) / N - 1, (2 * j + 1) / N - 1);
          const g = r.glsl.slice((j * 6 * N + f * N + i) * 4, (j * 6 * N + f * N + i) * 4 + 3);
          for (let c = 0; c < 3; c++) {
            glsl = Math.max(glsl, Math.abs(g[c]! - ts[c]!));
            wasm = Math.max(wasm, Math.abs(r.wasm[k]![c]! - ts[c]!));
          }
        }
      }
    }
    return { glsl, wasm };
  };
  const same = worst(0);
  const shifted = worst(1);
  console.log(`cube faces: GLSL vs TS ${same.glsl.toExponential(2)}, wasm vs TS ${same.wasm.toExponential(2)} over ${6 * N * N} points; against the next face ${shifted.glsl.toFixed(2)}, ${shifted.wasm.toFixed(2)}`);
  // The C++ and TypeScript tables are exact (+-1, 0 and texel centres in float64); the GPU
  // computes in float32 (texel centres are exact binary fractions for n = 8): 1e-6.
  expect(same.wasm).toBe(0);
  expect(same.glsl).toBeLessThan(1e-6);
  expect(shifted.wasm).toBeGreaterThan(1);
  expect(shifted.glsl).toBeGreaterThan(1);
});

test('the roughness-to-LOD mapping is the same in GLSL and TypeScript', async ({ page }) => {
  await openLab(page);
  const count = 101;
  const levels = 6;
  const gpu = await page.evaluate(({ count, levels }) => {
    const { gpu, blocks: lab } = window.lumicapLab!;
    const pass = new lab.SpecularLodProbePass(gpu);
    const out = Array.from(pass.run(count, levels));
    pass.dispose();
    return out;
  }, { count, levels });
  let worst = 0;
  let worstShifted = 0;
  for (let i = 0; i < count; i++) {
    const r = gpu[4 * i + 1]!;
    worst = Math.max(worst, Math.abs(gpu[4 * i]! - specularLod(r, levels)));
    // A different level count shows the comparison can fail.
    worstShifted = Math.max(worstShifted, Math.abs(gpu[4 * i]! - specularLod(r, levels + 1)));
  }
  console.log(`specularLod: GLSL vs TS worst ${worst.toExponential(2)} over ${count} roughnesses; against levels + 1: ${worstShifted.toFixed(2)}`);
  // float32 on the GPU against float64, and the spread table's linear interpolation in both: 1e-4 of a level.
  expect(worst).toBeLessThan(1e-4);
  expect(worstShifted).toBeGreaterThan(0.1);
  // The mapping's ends and its inverse: r = 0 reads the mirror (-1), r = 1 the irradiance cube (levels), each level's roughness its own mip.
  expect(specularLod(0, levels)).toBe(-1);
  expect(Math.abs(specularLod(1, levels) - levels)).toBeLessThan(1e-12);
  for (let l = 0; l < levels; l++) expect(Math.abs(specularLod(levelRoughness(l, levels), levels) - l)).toBeLessThan(1e-9);
});
