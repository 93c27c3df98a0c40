// GPU pass: a probe's map rendered into a kept image's view beside the image's own grey
// (shaders/passes/mapView.frag), for the drift correction's registration, and read back
// asynchronously (pixel buffer + fence, collected on a later frame: no GPU wait on the
// frame that asks). RGBA32F registration image, 160 x 120 by default: 307 KB per read.
import frag from '../../../../shaders/passes/mapView.frag?raw';
import type { Intrinsics, Pose } from '../../common/camera';
import { type FencedRead, collectFencedRead, discardFencedRead, fencePassed, requestFencedRead } from '../fencedRead';
import { FullscreenPass } from '../fullscreenPass';
import type { GpuContext } from '../gpuContext';
import { createRenderbufferTarget } from '../targets';

/** What the pass renders from: the map, the kept image, its pose, its intrinsics at the registration size. */
export interface MapViewInput {
  radiance: WebGLTexture;
  image: WebGLTexture;
  inverseResponse: WebGLTexture;
  worldFromCamera: Pose;
  /** Of the registration image (the kept image's, scaled to `width` x `height`). */
  intrinsics: Intrinsics;
  exposureSeconds: number;
}

/** A read in flight: collect() it on a later frame. */
export interface PendingMapView {
  readonly width: number;
  readonly height: number;
  readonly read: FencedRead;
}

/** Per pixel (row 0 = top): camera grey, map grey, map coverage, 1. */
export type MapViewPixels = Float32Array;

export class MapViewPass extends FullscreenPass {
  private target: { renderbuffer: WebGLRenderbuffer; framebuffer: WebGLFramebuffer; width: number; height: number } | null = null;

  constructor(gpu: GpuContext) {
    super(gpu, 'mapView', frag, { blend: null, textureUnits: [0, 1, 2] });
  }

  /** Renders the view and starts its read-back. */
  render(input: MapViewInput): PendingMapView {
    const gl = this.gl;
    const { width, height } = input.intrinsics;
    const t = this.targetOf(width, height);
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, input.radiance, 'uRadiance');
      this.bindTexture(1, gl.TEXTURE_2D, input.image, 'uImage');
      this.bindTexture(2, gl.TEXTURE_2D, input.inverseResponse, 'uInverseResponse');
      const q = input.worldFromCamera.orientation;
      gl.uniform4f(p.uniform('uWorldFromCamera'), q[0], q[1], q[2], q[3]);
      const k = input.intrinsics;
      gl.uniform4f(p.uniform('uIntrinsics'), k.fx, k.fy, k.cx, k.cy);
      gl.uniform2f(p.uniform('uSize'), width, height);
      gl.uniform1f(p.uniform('uExposureSeconds'), input.exposureSeconds);
      this.drawInto(t.framebuffer, [0, 0, width, height]);
    });
    return { width, height, read: requestFencedRead(gl, [{ framebuffer: t.framebuffer, width, height }]) };
  }

  /**
   * The pixels once the GPU has them (rows top-down), else null; wait: block until then
   * (tests and the eval, which settle every registration deterministically).
   */
  collect(p: PendingMapView, wait = false): MapViewPixels | null {
    const gl = this.gl;
    if (!wait && !fencePassed(gl, p.read)) return null;
    const bottomUp = collectFencedRead(gl, p.read)[0]!;
    const row = p.width * 4;
    const out = new Float32Array(bottomUp.length);
    for (let y = 0; y < p.height; y++) out.set(bottomUp.subarray((p.height - 1 - y) * row, (p.height - y) * row), y * row);
    return out;
  }

  release(p: PendingMapView): void {
    discardFencedRead(this.gl, p.read);
  }

  private targetOf(width: number, height: number): { renderbuffer: WebGLRenderbuffer; framebuffer: WebGLFramebuffer; width: number; height: number } {
    if (this.target && this.target.width === width && this.target.height === height) return this.target;
    this.disposeTarget();
    this.target = { ...createRenderbufferTarget(this.gl, width, height, this.gl.RGBA32F), width, height };
    return this.target;
  }

  private disposeTarget(): void {
    if (!this.target) return;
    this.gl.deleteRenderbuffer(this.target.renderbuffer);
    this.gl.deleteFramebuffer(this.target.framebuffer);
    this.target = null;
  }

  override dispose(): void {
    this.disposeTarget();
    super.dispose();
  }
}
