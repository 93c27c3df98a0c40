// The view: draws one frame from the scene's state, and nothing else. For a replayed or
// synthetic frame: the camera image (letterboxed), the placed object lit by the light
// chosen for its place with its shadow on the floor (groundShadow.ts), optionally a
// second copy under the ground truth (split view), and the current probe's map as a
// debug cross. For live AR the caller binds the XR
// layer and draws only the object, once per XR view (drawObject).
import type { Frame } from '../sources/frame';
import type { CameraResponse } from '../sources/sessionSchema';
import { createForwardResponseTexture } from '../capture/inverseResponseTexture';
import type { GpuContext } from '../gpu/gpuContext';
import { CameraBackdropPass } from '../gpu/passes/cameraBackdrop';
import { type ClipFlagsView, CubePreviewPass } from '../gpu/passes/cubePreview';
import type { IblProcessor, ProbeLighting } from '../ibl/iblProcessor';
import type { ProbePipeline } from '../ibl/probePipeline';
import { type Mat4, cameraFromWorld, clipFromCamera, multiply } from './cameraMatrices';
import { GroundShadow } from './groundShadow';
import { type DiffuseSource, ObjectRenderer } from './objectRenderer';
import { type FloorPlacement, besideAnchor, standingTransform } from './placement';
import { SceneLighting } from './sceneLighting';

export interface GroundTruthLighting {
  lighting: ProbeLighting;
  /** Captured radiance is in units of radiance x radianceScale (x ISO/100, 1 here). */
  scale: number;
  name: string;
  /** Frees the lighting and the radiance cube it reads as its mirror. */
  release(): void;
}

/** Everything a frame is drawn from. */
export interface SceneState {
  /** The capture of the current source (null: none yet). */
  pipeline: ProbePipeline | null;
  /** Where the object stands (null: not placed). */
  placement: FloorPlacement | null;
  /** A second copy beside the first, lit by the ground truth (sessions that have it). */
  splitView: boolean;
  groundTruth: GroundTruthLighting | null;
  diffuse: DiffuseSource;
  /** The object's shadow on the floor, from its light (?shadow=off: none). */
  groundShadow: boolean;
  /** The debug cross: a probe's radiance map and the exposure it is shown at (null: none). */
  preview: { radiance: WebGLTexture; exposure: number; clip: ClipFlagsView | null } | null;
}

export interface CameraView {
  clipFromWorld: Mat4;
  cameraPosition: readonly number[];
}

export class SceneRenderer {
  readonly objects: ObjectRenderer;
  readonly lighting: SceneLighting;
  /** The object's shadow, and the split view's second copy's (each from its own light). */
  readonly shadows: [GroundShadow, GroundShadow];
  private readonly backdrop: CameraBackdropPass;
  private readonly previewPass: CubePreviewPass;
  private forwardResponse: WebGLTexture;
  /** The response forwardResponse was made from (set after every build: usually the same). */
  private response: CameraResponse | null = null;

  constructor(
    private readonly gpu: GpuContext,
    ibl: IblProcessor,
  ) {
    this.objects = new ObjectRenderer(gpu);
    this.lighting = new SceneLighting(gpu, ibl);
    this.shadows = [new GroundShadow(gpu), new GroundShadow(gpu)];
    this.backdrop = new CameraBackdropPass(gpu);
    this.previewPass = new CubePreviewPass(gpu);
    this.forwardResponse = createForwardResponseTexture(gpu.gl, null);
  }

  /** The rendered object goes through the camera's response, so object and backdrop match. */
  setCameraResponse(response: CameraResponse | null): void {
    if (response === this.response) return;
    this.response = response;
    this.gpu.gl.deleteTexture(this.forwardResponse);
    this.forwardResponse = createForwardResponseTexture(this.gpu.gl, response);
  }

  /**
   * The object at its placement for one camera, into the bound framebuffer and viewport;
   * returns which light it got (null: no object loaded or placed, nothing drawn).
   */
  drawObject(view: CameraView, state: SceneState, exposureSeconds: number, nowSeconds: number): string | null {
    if (!this.objects.loaded || !state.placement) return null;
    const bounds = { min: this.objects.boundsMin, max: this.objects.boundsMax };
    const anchor = state.placement.anchor;
    const choice = this.lighting.choose(state.pipeline, anchor, exposureSeconds, nowSeconds);
    const common = { ...view, brdfLut: this.lighting.brdfLut, forwardResponse: this.forwardResponse, exposureSeconds, diffuse: state.diffuse };
    const first = { worldFromObject: standingTransform(bounds, anchor), a: choice.a, b: choice.b, mixB: choice.mixB };
    const truth = state.splitView ? state.groundTruth : null;
    // The same object 1.5 object-heights to the right, under the true light of the scene.
    const t = truth ? { lighting: truth.lighting, scale: truth.scale } : null;
    const second = t ? { worldFromObject: standingTransform(bounds, besideAnchor(state.placement)), a: t, b: t, mixB: 0 } : null;
    // Both shadows before either object: a square may reach under the other copy.
    if (state.groundShadow) {
      [first, second].forEach((copy, i) => {
        if (!copy) return;
        const shadow = this.shadows[i]!;
        shadow.update({ objects: this.objects, worldFromObject: copy.worldFromObject, bounds, floorY: anchor[1]! }, (copy.mixB < 0.5 ? copy.a : copy.b).lighting);
        shadow.draw(view.clipFromWorld);
      });
    }
    this.objects.draw({ ...common, ...first });
    if (!second) return choice.description;
    this.objects.draw({ ...common, ...second, keepDepth: true });
    return `left: ${choice.description}; right: ground truth (${truth!.name})`;
  }

  /**
   * A replayed or synthetic frame on the canvas, the object exposed like the camera image
   * (exposureSeconds: the frame's, its estimate, or 1); returns which light the object got
   * (null: no object).
   */
  drawFrame(frame: Frame, state: SceneState, nowSeconds: number, exposure: number): string | null {
    const gl = this.gpu.gl;
    this.backdrop.upload(frame.image);
    this.backdrop.drawToCanvas();
    const [x, y, w, h] = this.backdrop.imageRect();
    const previous = gl.getParameter(gl.VIEWPORT) as Int32Array;
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(x, y, w, h);
    const view = { clipFromWorld: multiply(clipFromCamera(frame.intrinsics), cameraFromWorld(frame.worldFromCamera)), cameraPosition: frame.worldFromCamera.position };
    const description = this.drawObject(view, state, exposure, nowSeconds);
    gl.viewport(previous[0]!, previous[1]!, previous[2]!, previous[3]!);
    if (state.preview) {
      const pw = Math.round(gl.drawingBufferWidth * 0.4);
      const ph = Math.round((pw * 3) / 4);
      this.previewPass.draw(state.preview.radiance, [gl.drawingBufferWidth - pw, 0, pw, ph], state.preview.exposure, state.preview.clip);
    }
    return description;
  }

  dispose(): void {
    this.objects.dispose();
    this.lighting.dispose();
    for (const shadow of this.shadows) shadow.dispose();
    this.backdrop.dispose();
    this.previewPass.dispose();
    this.gpu.gl.deleteTexture(this.forwardResponse);
  }
}
