// How a build's IBL work is spread over frames (ibl/iblProcessor.ts iblSteps): every draw
// (six irradiance faces, six faces of every prefilter level) exactly once and in order,
// no step over the read budget unless it is a single draw, and a step is not closed while
// the next draw still fits (greedy), so the count is the fewest in that order.
import { describe, expect, it } from 'vitest';
import { prefilterFaceReads } from '../../web/src/gpu/passes/ggxPrefilter';
import { irradianceFaceReads } from '../../web/src/gpu/passes/irradianceConvolve';
import { IBL_STEP_READS, IRRADIANCE_SIZE, SPECULAR_LEVELS, iblSteps, specularCubeSize } from '../../web/src/ibl/iblProcessor';

function reads(d: ReturnType<typeof iblSteps>[number][number], radiance: number, specular: number, levels: number): number {
  return d.kind === 'irradiance' ? irradianceFaceReads(IRRADIANCE_SIZE, radiance) : prefilterFaceReads(d.level, levels, specular, radiance);
}

describe('iblSteps', () => {
  for (const radiance of [16, 32, 64, 128, 256]) {
    it(`covers every draw once, in order, within the budget (radiance ${radiance} px)`, () => {
      const specular = specularCubeSize(radiance);
      const levels = Math.min(SPECULAR_LEVELS, Math.log2(specular) + 1);
      const steps = iblSteps(radiance, specular, levels);
      const flat = steps.flat();
      const want = [...[0, 1, 2, 3, 4, 5].map((face) => `irradiance ${face}`), ...Array.from({ length: levels * 6 }, (_, k) => `prefilter ${Math.floor(k / 6)} ${k % 6}`)];
      expect(flat.map((d) => (d.kind === 'irradiance' ? `irradiance ${d.face}` : `prefilter ${d.level} ${d.face}`))).toEqual(want);
      for (const [k, step] of steps.entries()) {
        const total = step.reduce((a, d) => a + reads(d, radiance, specular, levels), 0);
        expect(step.length).toBeGreaterThan(0);
        if (step.length > 1) expect(total).toBeLessThanOrEqual(IBL_STEP_READS);
        const following = steps[k + 1]?.[0];
        if (following) expect(total + reads(following, radiance, specular, levels)).toBeGreaterThan(IBL_STEP_READS);
      }
    });
  }
  it('spreads a 128-px build over 13 frames instead of 36 and a heavy first one', () => {
    expect(iblSteps(128, 128, 6).length).toBe(13);
    expect(IBL_STEP_READS).toBe(16 * 16 * 6 * 32 * 32);
  });
});
