// The split view's ground truth: a synthetic session's own panorama, as a 64-texel cube
// prefiltered like a probe (RGBA16F with mips), in the capture's radiance units.
import { decodeHdr } from '../common/panorama';
import type { GpuContext } from '../gpu/gpuContext';
import { EquirectToCubePass } from '../gpu/passes/equirectToCube';
import { createCubeTarget, disposeTarget } from '../gpu/targets';
import type { IblProcessor } from '../ibl/iblProcessor';
import type { GroundTruthLighting } from '../render/sceneRenderer';
import type { SourceInfo } from '../sources/frameSource';

/** null when the source has no ground truth or its panorama cannot be fetched (no split view then). */
export async function loadGroundTruth(gpu: GpuContext, ibl: IblProcessor, source: SourceInfo): Promise<GroundTruthLighting | null> {
  const gt = source.groundTruthPanorama;
  if (!gt) return null;
  try {
    const r = await fetch(`data/hdri/${gt.name}`);
    if (!r.ok) return null;
    const pano = decodeHdr(new Uint8Array(await r.arrayBuffer()));
    const gl = gpu.gl;
    const cube = createCubeTarget(gl, 64, gl.RGBA16F, 'ground truth', 7);
    const pass = new EquirectToCubePass(gpu, pano);
    pass.run(cube);
    pass.dispose();
    // The cube stays: it is the lighting's mirror (releaseGroundTruth frees both).
    const lighting = ibl.process(cube, null);
    return { lighting, scale: gt.radianceScale, name: gt.name, release: () => (ibl.release(lighting), disposeTarget(gl, cube)) };
  } catch {
    return null;
  }
}
