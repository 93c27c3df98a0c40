// The placed object's shadow on the real floor, from the light it is lit by
// (common/groundShadow.ts: Debevec 1998's differential rendering, the floor darkened by
// E_unblocked / E). Three steps:
//   maps    the object's depth from each of the hemisphere's cells and each compact
//           source of the lighting (shadowDepth.vert; one layer each);
//   ratio   E_unblocked / E over a floor square around the object (groundShadowRatio.frag);
//   draw    the square in the camera's view, the camera image darkened by alpha blending
//           (groundShadow.frag), before the object is drawn over it.
// Maps and ratio are made again only when the object, its placement or the lighting
// changed (ObjectRenderer.geometryVersion, ProbeLighting.generation): a frame otherwise
// draws one textured square.
import drawFrag from '../../../shaders/passes/groundShadow.frag?raw';
import drawVert from '../../../shaders/passes/groundShadow.vert?raw';
import ratioFrag from '../../../shaders/passes/groundShadowRatio.frag?raw';
import depthFrag from '../../../shaders/passes/shadowDepth.frag?raw';
import depthVert from '../../../shaders/passes/shadowDepth.vert?raw';
import { COMPACT_SOURCE_COUNT } from '../common/compactSources';
import { GROUND_SHADOW_DIRECTIONS, GROUND_SHADOW_EXTENT_RADII, GROUND_SHADOW_FLOOR_PX, GROUND_SHADOW_MAP_PX } from '../common/groundShadow';
import type { GpuContext } from '../gpu/gpuContext';
import { withPassState } from '../gpu/passState';
import type { Program } from '../gpu/program';
import { createFloatTarget2D, createShadowMapArray } from '../gpu/targets';
import type { ProbeLighting } from '../ibl/iblProcessor';
import type { Mat4 } from './cameraMatrices';
import type { ObjectRenderer } from './objectRenderer';
import type { Bounds } from './placement';

const LAYERS = GROUND_SHADOW_DIRECTIONS + COMPACT_SOURCE_COUNT;
/** Animated models may leave their rest bounds: the maps' sphere is this much larger. */
const BOUNDS_MARGIN = 1.25;
/** Comparison bias, in the maps' depth units (0..1 across the sphere's diameter): half a texel's worth at a 45-degree slope. */
const DEPTH_BIAS = 0.5 / GROUND_SHADOW_MAP_PX;
/** The residual's mip read per cell: the face size whose texel holds a cell's solid angle, 2 pi / K (3.3 texels a face at K = 32). */
const CELL_FACE_TEXELS = Math.sqrt((4 * Math.PI) / 6 / ((2 * Math.PI) / GROUND_SHADOW_DIRECTIONS));

/** Where the object stands, as the shadow needs it. */
export interface ShadowCaster {
  objects: ObjectRenderer;
  worldFromObject: Mat4;
  bounds: Bounds;
  /** The floor's height under the object (its anchor's y), metres. */
  floorY: number;
}

export class GroundShadow {
  private readonly gl: WebGL2RenderingContext;
  private readonly maps;
  private readonly ratio;
  private readonly depthProgram: Program;
  private readonly ratioProgram: Program;
  private readonly drawProgram: Program;
  private readonly emptyVao: WebGLVertexArrayObject;
  private key = '';
  /** The floor square: world centre on the floor, half side (metres). */
  private floor: [number, number, number, number] = [0, 0, 0, 0];
  private readonly lightingIds = new WeakMap<ProbeLighting, number>();
  private nextLightingId = 1;
  /** Times the maps and the ratio were made (tests: a still scene makes them once). */
  updates = 0;

  constructor(private readonly gpu: GpuContext) {
    const gl = gpu.gl;
    this.gl = gl;
    this.maps = createShadowMapArray(gl, GROUND_SHADOW_MAP_PX, LAYERS, 'ground shadow maps');
    this.ratio = createFloatTarget2D(gl, GROUND_SHADOW_FLOOR_PX, GROUND_SHADOW_FLOOR_PX, gl.LINEAR);
    this.depthProgram = gpu.program('shadowDepth', depthFrag, {}, depthVert);
    this.ratioProgram = gpu.program('groundShadowRatio', ratioFrag);
    this.drawProgram = gpu.program('groundShadow', drawFrag, {}, drawVert);
    this.depthProgram.bindUniformBlock('CompactSources', 0);
    this.ratioProgram.bindUniformBlock('CompactSources', 0);
    this.emptyVao = gl.createVertexArray()!;
  }

  /** The ratio texture (E_unblocked / E in every channel, RGBA32F) and the square it covers: tests. */
  get floorRatio(): { texture: WebGLTexture; framebuffer: WebGLFramebuffer; centre: readonly number[]; halfSide: number; px: number } {
    return { ...this.ratio, centre: this.floor.slice(0, 3), halfSide: this.floor[3], px: GROUND_SHADOW_FLOOR_PX };
  }

  /** Makes the maps and the ratio again if the object, its placement or the lighting changed. */
  update(caster: ShadowCaster, lighting: ProbeLighting): void {
    const { centre, radius } = boundingSphere(caster);
    const key = [this.idOf(lighting), lighting.generation, caster.objects.geometryVersion, ...caster.worldFromObject, caster.floorY].join(' ');
    if (key === this.key) return;
    this.key = key;
    this.updates++;
    this.floor = [centre[0], caster.floorY, centre[2], GROUND_SHADOW_EXTENT_RADII * radius];
    const gl = this.gl;
    const sphere = [centre[0], centre[1], centre[2], radius] as const;
    withPassState(gl, { blend: null, depthTest: true, cullFace: false, textureUnits: [0, 1] }, () => {
      gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, lighting.sources.buffer);
      const depth = this.depthProgram;
      depth.use();
      gl.uniform4f(depth.uniform('uBoundingSphere'), ...sphere);
      gl.viewport(0, 0, this.maps.size, this.maps.size);
      this.maps.framebuffers.forEach((fb, layer) => {
        gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
        gl.clear(gl.DEPTH_BUFFER_BIT);
        gl.uniform1i(depth.uniform('uLayer'), layer);
        caster.objects.drawGeometry(depth, caster.worldFromObject);
      });
      gl.disable(gl.DEPTH_TEST);
      const r = this.ratioProgram;
      r.use();
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.maps.texture);
      gl.uniform1i(r.uniform('uShadowMaps'), 0);
      gl.activeTexture(gl.TEXTURE1);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, lighting.mirror);
      gl.uniform1i(r.uniform('uResidual'), 1);
      gl.uniform1f(r.uniform('uResidualLod'), Math.max(0, Math.log2((lighting.residual?.size ?? lighting.size) / CELL_FACE_TEXELS)));
      gl.uniform4f(r.uniform('uBoundingSphere'), ...sphere);
      gl.uniform4fv(r.uniform('uFloor'), this.floor);
      gl.uniform1f(r.uniform('uFloorPx'), GROUND_SHADOW_FLOOR_PX);
      gl.uniform1f(r.uniform('uDepthBias'), DEPTH_BIAS);
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.ratio.framebuffer);
      gl.viewport(0, 0, GROUND_SHADOW_FLOOR_PX, GROUND_SHADOW_FLOOR_PX);
      this.gpu.drawTriangle();
      gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, null);
    });
  }

  /** The floor square into the bound framebuffer and viewport, blended over what is there (the camera image). */
  draw(clipFromWorld: Mat4): void {
    const gl = this.gl;
    const over = { equationRgb: gl.FUNC_ADD, equationAlpha: gl.FUNC_ADD, srcRgb: gl.ONE, dstRgb: gl.ONE_MINUS_SRC_ALPHA, srcAlpha: gl.ONE, dstAlpha: gl.ONE_MINUS_SRC_ALPHA };
    withPassState(gl, { blend: over, depthTest: false, cullFace: false, textureUnits: [0] }, () => {
      const p = this.drawProgram;
      p.use();
      gl.uniformMatrix4fv(p.uniform('uClipFromWorld'), false, clipFromWorld);
      gl.uniform4fv(p.uniform('uFloor'), this.floor);
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, this.ratio.texture);
      gl.uniform1i(p.uniform('uRatio'), 0);
      gl.bindVertexArray(this.emptyVao);
      gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);
    });
  }

  private idOf(lighting: ProbeLighting): number {
    let id = this.lightingIds.get(lighting);
    if (id === undefined) this.lightingIds.set(lighting, (id = this.nextLightingId++));
    return id;
  }

  dispose(): void {
    const gl = this.gl;
    gl.deleteTexture(this.maps.texture);
    for (const fb of this.maps.framebuffers) gl.deleteFramebuffer(fb);
    gl.deleteTexture(this.ratio.texture);
    gl.deleteFramebuffer(this.ratio.framebuffer);
    gl.deleteVertexArray(this.emptyVao);
  }
}

/** The placed object's bounding sphere (world), from its rest bounds under worldFromObject, with the margin. */
function boundingSphere(c: ShadowCaster): { centre: [number, number, number]; radius: number } {
  const m = c.worldFromObject;
  const mid = [0, 1, 2].map((i) => (c.bounds.min[i]! + c.bounds.max[i]!) / 2);
  const centre: [number, number, number] = [0, 1, 2].map((r) => m[r]! * mid[0]! + m[4 + r]! * mid[1]! + m[8 + r]! * mid[2]! + m[12 + r]!) as [number, number, number];
  const half = [0, 1, 2].map((i) => (c.bounds.max[i]! - c.bounds.min[i]!) / 2);
  const scale = Math.max(...[0, 1, 2].map((col) => Math.hypot(m[4 * col]!, m[4 * col + 1]!, m[4 * col + 2]!)));
  return { centre, radius: Math.max(1e-4, BOUNDS_MARGIN * scale * Math.hypot(half[0]!, half[1]!, half[2]!)) };
}
