// Constants defined once: the cube-face table is written in TypeScript (common/cubeFaces.ts),
// injected into every shader, and kept in the C++ core; the three are evaluated on the
// same face points and must agree. Vertex attribute locations and glTF alpha modes reach
// the shaders as defines (a mismatch would not compile or would draw nothing).
import { expect, test } from '@playwright/test';
import { cubeFaceDirection } from '../web/src/common/cubeMath';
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
  let worstGlsl = 0;
  let worstWasm = 0;
  let k = 0;
  for (let f = 0; f < 6; f++) {
    for (let j = 0; j < N; j++) {
      for (let i = 0; i < N; i++, k++) {
        const ts = cubeFaceDirection(f, (2 * i + 1) / N - 1, (2 * j + 1) / N - 1);
        const g = r.glsl.slice((j * 6 * N + f * N + i) * 4, (j * 6 * N + f * N + i) * 4 + 3);
        for (let c = 0; c < 3; c++) {
          worstGlsl = Math.max(worstGlsl, Math.abs(g[c]! - ts[c]!));
          worstWasm = Math.max(worstWasm, Math.abs(r.wasm[k]![c]! - ts[c]!));
        }
      }
    }
  }
  console.log(`cube faces: GLSL vs TS ${worstGlsl.toExponential(2)}, wasm vs TS ${worstWasm.toExponential(2)} over ${6 * N * N} points`);
  // The C++ and TypeScript tables are exact (+-1, 0 and texel centres in float64); the GPU
  // computes in float32 (texel centres are exact binary fractions for n = 8): 1e-6.
  expect(worstWasm).toBe(0);
  expect(worstGlsl).toBeLessThan(1e-6);
  // The check can fail: a face's neighbour is far off.
  const other = cubeFaceDirection(1, -0.9375, -0.9375);
  expect(Math.abs(other[0] - cubeFaceDirection(0, -0.9375, -0.9375)[0])).toBeGreaterThan(1);
});
