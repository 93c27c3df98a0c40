// The split view's ground truth: a synthetic session's own panorama, as a 64-texel cube
// prefiltered like a probe (RGBA16F with mips), in the capture's radiance units.
import { decodeHdr } from '../common/panorama';
import { clipText } from '../common/untrustedText';
import type { GpuContext } from '../gpu/gpuContext';
import { EquirectToCubePass } from '../gpu/passes/equirectToCube';
import { createCubeTarget, disposeTarget } from '../gpu/targets';
import type { IblProcessor } from '../ibl/iblProcessor';
import type { GroundTruthLighting } from '../render/sceneRenderer';
import type { SourceInfo } from '../sources/frameSource';
import { PANORAMA_NAME_PATTERN } from '../sources/sessionSchema';

/**
 * null when the source has no ground truth; throws with the reason when its panorama
 * cannot be fetched or decoded (the caller says so; there is no split view then).
 * The name is a bare file name (the session schema's PANORAMA_NAME_PATTERN), so it
 * cannot choose a path outside data/hdri/.
 */
export async function loadGroundTruth(gpu: GpuContext, ibl: IblProcessor, source: SourceInfo): Promise<GroundTruthLighting | null> {
  const gt = source.groundTruthPanorama;
  if (!gt) return null;
  if (!PANORAMA_NAME_PATTERN.test(gt.name)) throw new Error(`the ground-truth panorama name ${JSON.stringify(clipText(gt.name, 80))} is not a file name`);
  {
    const where = `the ground-truth panorama data/hdri/${gt.name}`;
    const r = await fetch(`data/hdri/${encodeURIComponent(gt.name)}`);
    if (!r.ok) throw new Error(`${where} could not be fetched (HTTP ${r.status})`);
    let pano: ReturnType<typeof decodeHdr>;
    try {
      pano = decodeHdr(new Uint8Array(await r.arrayBuffer()));
    } catch (e) {
      // A static host may answer a missing file with its index page (HTTP 200).
      throw new Error(`${where} is missing or ${clipText((e as Error).message, 120)}`);
    }
    const gl = gpu.gl;
    const cube = createCubeTarget(gl, 64, gl.RGBA16F, 'ground truth', 7);
    const pass = new EquirectToCubePass(gpu, pano);
    pass.run(cube);
    pass.dispose();
    // The cube stays: it is the lighting's mirror (releaseGroundTruth frees both).
    const lighting = ibl.process(cube, null);
    return { lighting, scale: gt.radianceScale, name: gt.name, release: () => (ibl.release(lighting), disposeTarget(gl, cube)) };
  }
}
