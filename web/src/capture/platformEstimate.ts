// What the platform says about the light (live AR, WebXR light estimation), held for the
// capture in the capture's space: its SH9 radiance, a copy of its reflection cube map
// and its main light. The builds take them at the capture's scale (fit on their data):
// the SH or the cube as the hole fill's prior (holeFill.ts), the main light where the
// camera has not looked (platformMainLight.ts). CaptureOptions.platformEstimate says
// which are used.
import { PLATFORM_CUBE_FACE_PX, PlatformCubeCopyPass } from '../gpu/passes/platformCubeCopy';
import type { PlatformEstimate } from '../gpu/passes/fillPriorInput';
import type { GpuContext } from '../gpu/gpuContext';
import { type LayeredTarget, createCubeTarget, disposeTarget } from '../gpu/targets';
import type { PlatformEstimateUse } from './captureOptions';
import type { PlatformMainLight } from './platformMainLight';

const finite = (v: ArrayLike<number>) => Array.from(v).every(Number.isFinite);

export class PlatformLightEstimate {
  private sh: Float32Array | null = null;
  private cube: LayeredTarget | null = null;
  private copy: PlatformCubeCopyPass | null = null;
  private hasCube = false;
  private light: PlatformMainLight | null = null;

  constructor(private gpu: GpuContext) {}

  /**
   * After a lost context: the cube copy and its pass died with it. The SH and the main
   * light (CPU) stay; the cube comes again with the platform's next one (live AR asks for
   * it again on restore: XrLightEstimation.rebind), the SH is the prior until then.
   */
  restoreGpu(gpu: GpuContext): void {
    this.gpu = gpu;
    this.cube = null;
    this.copy = null;
    this.hasCube = false;
  }

  /** WebXR's SH9 radiance (27 floats, capture space), or null. */
  setSh(sh: ArrayLike<number> | null): void {
    if (sh !== null && (sh.length !== 27 || !finite(sh))) throw new Error(`a platform light estimate has 27 finite SH9 coefficients, got ${sh.length}`);
    this.sh = sh ? Float32Array.from(sh) : null;
  }

  /**
   * Copies the platform's reflection cube (a cube texture of this context, sRGB8 or
   * RGBA16F) into the capture's own cube, rotated by `probeFromCapture` (3 x 3,
   * column-major: a capture-space direction into the probe's space); null forgets it.
   */
  setReflection(source: WebGLTexture | null, probeFromCapture: Float32Array): void {
    if (source === null) {
      this.hasCube = false;
      return;
    }
    if (probeFromCapture.length !== 9 || !finite(probeFromCapture)) throw new Error(`probeFromCapture is a finite 3 x 3 matrix (9 floats), got ${probeFromCapture.length}`);
    const gl = this.gpu.gl;
    this.cube ??= createCubeTarget(gl, PLATFORM_CUBE_FACE_PX, gl.RGBA16F, 'platform reflection cube');
    this.copy ??= new PlatformCubeCopyPass(this.gpu);
    this.copy.run(source, probeFromCapture, this.cube);
    this.hasCube = true;
  }

  /** The platform's main light in the capture's space, or null (none, or intensity 0). */
  setMainLight(light: PlatformMainLight | null): void {
    if (light !== null && !(finite(light.directionToLight) && finite(light.intensity) && Math.hypot(...light.directionToLight) > 0.5)) throw new Error('a platform main light has a finite unit direction and a finite intensity');
    this.light = light;
  }

  /** The hole fill's prior under `use`: the cube when there is one ('reflection'), else the SH, else null. */
  prior(use: PlatformEstimateUse): PlatformEstimate | null {
    if (use === 'off') return null;
    if (use === 'reflection' && this.hasCube && this.cube) return { kind: 'cube', cube: this.cube.texture };
    return this.sh ? { kind: 'sh', sh: this.sh } : null;
  }

  /** The main light under `use` ('reflection' only), or null. */
  mainLight(use: PlatformEstimateUse): PlatformMainLight | null {
    return use === 'reflection' ? this.light : null;
  }

  /** The platform's reflection cube as the capture holds it (tests), or null. */
  get reflectionCube(): LayeredTarget | null {
    return this.hasCube ? this.cube : null;
  }

  dispose(): void {
    if (this.cube) disposeTarget(this.gpu.gl, this.cube);
    this.copy?.dispose();
    this.cube = null;
    this.copy = null;
    this.hasCube = false;
  }
}
