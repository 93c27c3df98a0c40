// A probe's lighting on a row of material spheres, drawn by lumicap's own split-sum
// shading (ObjectRenderer) into an offscreen RGBA8 image: a preview of captured light,
// and the reference the three.js example is compared with (same spheres, camera and
// exposure there). Spheres of radius 0.5 m, 1.25 m apart along x, centred on the origin,
// seen from (0, 0, 4) looking down -Z; each sphere gets a `size` square.
import { createForwardResponseTexture } from '../capture/inverseResponseTexture';
import type { GpuContext } from '../gpu/gpuContext';
import type { ProbeLighting } from '../ibl/iblProcessor';
import { cameraFromWorld, clipFromCamera, multiply } from './cameraMatrices';
import { ObjectRenderer } from './objectRenderer';
import { sphereScene } from './sphereScene';

export interface PreviewMaterial {
  /** Linear base colour. */
  baseColor: readonly [number, number, number];
  metallic: number;
  roughness: number;
}

/** The preview's camera: position, horizontal and vertical focal length per sphere square (pixels = factor x size). */
export const PREVIEW_CAMERA = { position: [0, 0, 4] as const, focalPerSize: 3.2, spacingMetres: 1.25, radiusMetres: 0.5 };

export function previewSphereCentre(i: number, count: number): [number, number, number] {
  return [(i - (count - 1) / 2) * PREVIEW_CAMERA.spacingMetres, 0, 0];
}

export class ProbePreview {
  private readonly gl: WebGL2RenderingContext;
  private readonly forward: WebGLTexture;
  private readonly fb: WebGLFramebuffer;
  private readonly colour: WebGLRenderbuffer;
  private readonly depth: WebGLRenderbuffer;
  readonly width: number;

  private constructor(
    gpu: GpuContext,
    private readonly spheres: ObjectRenderer,
    readonly count: number,
    readonly size: number,
  ) {
    const gl = gpu.gl;
    this.gl = gl;
    this.width = count * size;
    // The camera's response is sRGB here: a display image, as three.js's sRGB output.
    this.forward = createForwardResponseTexture(gl, { kind: 'named', name: 'srgb' });
    this.fb = gl.createFramebuffer()!;
    this.colour = gl.createRenderbuffer()!;
    this.depth = gl.createRenderbuffer()!;
    const previousRb = gl.getParameter(gl.RENDERBUFFER_BINDING) as WebGLRenderbuffer | null;
    const previousFb = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindRenderbuffer(gl.RENDERBUFFER, this.colour);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGBA8, this.width, size);
    gl.bindRenderbuffer(gl.RENDERBUFFER, this.depth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, this.width, size);
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fb);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, this.colour);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, this.depth);
    gl.bindFramebuffer(gl.FRAMEBUFFER, previousFb);
    gl.bindRenderbuffer(gl.RENDERBUFFER, previousRb);
  }

  static async create(gpu: GpuContext, materials: readonly PreviewMaterial[], size = 128): Promise<ProbePreview> {
    const spheres = new ObjectRenderer(gpu);
    await spheres.setModel(sphereScene(materials.map((m, i) => ({ center: previewSphereCentre(i, materials.length), radius: PREVIEW_CAMERA.radiusMetres, ...m }))));
    return new ProbePreview(gpu, spheres, materials.length, size);
  }

  /** The spheres under a probe's lighting at an exposure: RGBA8, rows bottom-up (readPixels order); alpha 0 off the spheres. */
  render(lighting: ProbeLighting, brdfLut: WebGLTexture, exposure: number): Uint8Array {
    const gl = this.gl;
    const n = this.size;
    const w = this.width;
    const previousFb = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const viewport = gl.getParameter(gl.VIEWPORT) as Int32Array;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fb);
    gl.viewport(0, 0, w, n);
    gl.clearColor(0, 0, 0, 0);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    const f = PREVIEW_CAMERA.focalPerSize * n;
    const k = { fx: f, fy: f, cx: w / 2, cy: n / 2, width: w, height: n };
    const pose = { position: [...PREVIEW_CAMERA.position] as [number, number, number], orientation: [0, 0, 0, 1] as [number, number, number, number] };
    this.spheres.draw({
      clipFromWorld: multiply(clipFromCamera(k), cameraFromWorld(pose)), cameraPosition: pose.position, worldFromObject: new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]),
      a: { lighting, scale: 1 }, b: { lighting, scale: 1 }, mixB: 0, brdfLut, forwardResponse: this.forward, exposureSeconds: exposure, keepDepth: true,
    });
    const px = new Uint8Array(w * n * 4);
    gl.readPixels(0, 0, w, n, gl.RGBA, gl.UNSIGNED_BYTE, px);
    gl.bindFramebuffer(gl.FRAMEBUFFER, previousFb);
    gl.viewport(viewport[0]!, viewport[1]!, viewport[2]!, viewport[3]!);
    return px;
  }

  dispose(): void {
    this.spheres.dispose();
    this.gl.deleteTexture(this.forward);
    this.gl.deleteFramebuffer(this.fb);
    this.gl.deleteRenderbuffer(this.colour);
    this.gl.deleteRenderbuffer(this.depth);
  }
}
