// Draws a glTF object with split-sum PBR (shaders/passes/pbrObject.*) over the camera
// image: meshes and textures uploaded once (images decoded by the browser), then per
// frame one draw per primitive with the lighting sets chosen by the caller. For tests,
// coverage() counts the pixels of a view the object covers (a flat mask, read back).
import frag from '../../../shaders/passes/pbrObject.frag?raw';
import vert from '../../../shaders/passes/pbrObject.vert?raw';
import type { GltfAlphaMode, GltfMaterialData, GltfSceneData, GltfTextureRef } from '../core/lumicap_core';
import { mirroredState } from '../gpu/glStateMirror';
import type { GpuContext } from '../gpu/gpuContext';
import { type PassState, withPassState } from '../gpu/passState';
import type { Program } from '../gpu/program';
import { ATTRIBUTE } from '../gpu/shaderConstants';
import { createRenderbufferTarget } from '../gpu/targets';
import type { ProbeLighting } from '../ibl/iblProcessor';
import { type Mat4, multiply, normalMatrix } from './cameraMatrices';
import { DEFAULT_MATERIAL } from './gltfDefaults';
import { standingTransform } from './placement';

// The coverage mask: the object's triangles in flat white (no material, both faces).
const MASK_VERT = `#version 300 es
layout(location = ATTRIBUTE_POSITION) in vec3 aPosition;
uniform mat4 uClipFromModel;
void main() { gl_Position = uClipFromModel * vec4(aPosition, 1.0); }
`;
const MASK_FRAG = `#version 300 es
precision highp float;
out vec4 outColor;
void main() { outColor = vec4(1.0); }
`;

interface GpuPrimitive {
  vao: WebGLVertexArrayObject;
  buffers: WebGLBuffer[];
  count: number;
  material: number;
  worldFromModel: Float32Array;
  /** COLOR_0 present (else the attribute is the constant white). */
  hasColors: boolean;
}

/** What setPose changes (render/gltfAnimation.ts's GltfPose). */
export interface PrimitivePose {
  worldFromModel: Float32Array[];
  positions: Array<Float32Array | null>;
  normals: Array<Float32Array | null>;
  tangents: Array<Float32Array | null>;
}

/**
 * The material texture slots, in the shader's order (SLOT_* defines; uUvSet, uUvTransform
 * and uSlotTexture are indexed by slot).
 */
const SLOTS = [
  'baseColorTexture', 'metallicRoughnessTexture', 'normalTexture', 'occlusionTexture', 'emissiveTexture', 'specularStrengthTexture', 'specularColorTexture',
  'clearcoatTexture', 'clearcoatRoughnessTexture', 'clearcoatNormalTexture', 'sheenColorTexture', 'sheenRoughnessTexture',
  'transmissionTexture', 'thicknessTexture',
] as const;
type Slot = (typeof SLOTS)[number];
const SLOT_DEFINES = Object.fromEntries(SLOTS.map((slot, i) => [`SLOT_${slot.replace(/Texture$/, '').replace(/[A-Z]/g, (c) => `_${c}`).toUpperCase()}`, i]));

/**
 * The texture units a material's textures are bound to: a fragment shader has 16, and the
 * lighting takes 8 (units 7-14). A material's distinct textures (image, colour space and
 * sampler) are packed into these; each slot names the one it reads (uSlotTexture), so 14
 * slots share 8 units. A material with more distinct textures than units draws its last
 * slots without theirs, with a warning (setModel).
 */
const MATERIAL_UNITS = [0, 1, 2, 3, 4, 5, 6, 15] as const;

/** Whether a slot's image holds colour (decoded from sRGB on sampling) rather than data. */
function slotIsSrgb(m: GltfMaterialData, slot: Slot): boolean {
  return slot === 'baseColorTexture' || slot === 'emissiveTexture' || slot === 'specularColorTexture' || slot === 'sheenColorTexture' || (slot === 'metallicRoughnessTexture' && m.specularGlossiness);
}

/** A material's texture bindings and per-slot uniforms, made once per material. */
interface MaterialBindings {
  sets: Int32Array;
  transforms: Float32Array;
  /** Per slot: the index into `units` it samples, -1 for none. */
  slotTexture: Int32Array;
  units: Array<{ texture: WebGLTexture; sampler: WebGLSampler }>;
}

export type DiffuseSource = 'irradiance-cube' | 'sh9';

export interface LightingInput {
  lighting: ProbeLighting;
  /** Multiplies this set's radiance (brings it to the capture's units). */
  scale: number;
}

export interface DrawParams {
  clipFromWorld: Mat4;
  cameraPosition: readonly number[];
  worldFromObject: Mat4;
  a: LightingInput;
  b: LightingInput;
  mixB: number;
  brdfLut: WebGLTexture;
  forwardResponse: WebGLTexture;
  exposureSeconds: number;
  /** Energy-compensated split-sum (default); false: Karis 2013 single scattering. */
  multiScatter?: boolean;
  /** Draw into the depth of a previous draw (a second object in the same frame). */
  keepDepth?: boolean;
  /** Diffuse irradiance from the 16-texel irradiance cube (default: within 1% of brute
   * force) or from SH9 (band-limited: 1-7.5% off on scenes with a sun or bright window). */
  diffuse?: DiffuseSource;
}

/** glTF alpha modes as the shader's uAlphaMode values (defined here, injected as ALPHA_MODE_*). */
const ALPHA_MODE: Record<GltfAlphaMode, number> = { OPAQUE: 0, MASK: 1, BLEND: 2 };

/**
 * Texture units: 0-6 the material's slots (SLOTS), 7-14 lighting (two sets: specular,
 * diffuse, mirror) and the lookups; 15 is the scratch unit uploads use. A fragment shader
 * may have only 16 (WebGL2's minimum), so the diffuse source is a program variant.
 */
const TEXTURE_UNITS = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15] as const;


export class ObjectRenderer {
  private readonly gl: WebGL2RenderingContext;
  /** One program per diffuse source (DIFFUSE_FROM_CUBE: only its textures take units). */
  private readonly programs: Record<DiffuseSource, Program>;
  private readonly state: PassState;
  private primitives: GpuPrimitive[] = [];
  private materials: GltfMaterialData[] = [];
  private textures = new Map<string, WebGLTexture>(); // `${image}:${srgb}`
  /** Per material: its texture units and its slots' uniform arrays (made once, not per draw). */
  private bindings = new Map<number, MaterialBindings>();
  /** WebGL2 sampler objects by glTF sampler state (`${wrapS}:${wrapT}:${min}:${mag}`). */
  private samplers = new Map<string, WebGLSampler>();
  private images: Array<ImageBitmap | null> = [];
  private readonly white: WebGLTexture;
  private readonly gpu: GpuContext;
  private mask: { program: Program; framebuffer: WebGLFramebuffer; renderbuffer: WebGLRenderbuffer; width: number; height: number; pixels: Uint8Array } | null = null;
  boundsMin: number[] = [0, 0, 0];
  boundsMax: number[] = [0, 0, 0];
  /** Counts changes of the drawn geometry (a model, a pose): whoever caches a view of it (the ground shadow) compares. */
  geometryVersion = 0;

  constructor(gpu: GpuContext) {
    const gl = gpu.gl;
    this.gl = gl;
    this.gpu = gpu;
    const defines = Object.fromEntries(Object.entries(ALPHA_MODE).map(([name, value]) => [`ALPHA_MODE_${name}`, value]));
    this.programs = {
      'irradiance-cube': gpu.program('pbrObject', frag, { ...defines, ...SLOT_DEFINES, SLOT_COUNT: SLOTS.length, MATERIAL_TEXTURE_COUNT: MATERIAL_UNITS.length, DIFFUSE_FROM_CUBE: 1 }, vert),
      sh9: gpu.program('pbrObject', frag, { ...defines, ...SLOT_DEFINES, SLOT_COUNT: SLOTS.length, MATERIAL_TEXTURE_COUNT: MATERIAL_UNITS.length, DIFFUSE_FROM_CUBE: 0 }, vert),
    };
    // Blending (for BLEND materials) and culling are switched per material inside draw();
    // the helper restores them and the blend factors afterwards.
    const over = { equationRgb: gl.FUNC_ADD, equationAlpha: gl.FUNC_ADD, srcRgb: gl.SRC_ALPHA, dstRgb: gl.ONE_MINUS_SRC_ALPHA, srcAlpha: gl.SRC_ALPHA, dstAlpha: gl.ONE_MINUS_SRC_ALPHA };
    this.state = { blend: over, depthTest: true, cullFace: false, textureUnits: TEXTURE_UNITS };
    this.white = gl.createTexture()!;
    const previous = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
    gl.bindTexture(gl.TEXTURE_2D, this.white);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, 1, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array([255, 255, 255, 255]));
    gl.bindTexture(gl.TEXTURE_2D, previous);
  }

  get loaded(): boolean {
    return this.primitives.length > 0;
  }

  async setModel(scene: GltfSceneData): Promise<void> {
    this.disposeModel();
    const gl = this.gl;
    this.images = await Promise.all(
      scene.images.map(async (img) => {
        try {
          return await createImageBitmap(new Blob([img.bytes as BlobPart], { type: img.mimeType }), { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
        } catch {
          return null; // an undecodable texture falls back to white
        }
      }),
    );
    this.materials = scene.materials;
    for (const p of scene.primitives) {
      const vao = gl.createVertexArray()!;
      gl.bindVertexArray(vao);
      const buffers: WebGLBuffer[] = [];
      // Positions, normals and tangents change per frame when the primitive is skinned or morphed.
      const deforms = p.skin >= 0 || p.targetPositions.length > 0;
      const attribute = (location: number, data: Float32Array, size: number) => {
        const b = gl.createBuffer()!;
        gl.bindBuffer(gl.ARRAY_BUFFER, b);
        gl.bufferData(gl.ARRAY_BUFFER, data, deforms && location <= ATTRIBUTE.tangent ? gl.DYNAMIC_DRAW : gl.STATIC_DRAW);
        gl.enableVertexAttribArray(location);
        gl.vertexAttribPointer(location, size, gl.FLOAT, false, 0, 0);
        buffers.push(b);
      };
      attribute(ATTRIBUTE.position, p.positions, 3);
      attribute(ATTRIBUTE.normal, p.normals, 3);
      attribute(ATTRIBUTE.tangent, p.tangents, 4);
      attribute(ATTRIBUTE.texcoord, p.texcoords, 2);
      // No TEXCOORD_1: the slot that asks for it reads TEXCOORD_0's buffer (no copy).
      if (p.texcoords1.length > 0) attribute(ATTRIBUTE.texcoord1, p.texcoords1, 2);
      else {
        gl.bindBuffer(gl.ARRAY_BUFFER, buffers[3]!);
        gl.enableVertexAttribArray(ATTRIBUTE.texcoord1);
        gl.vertexAttribPointer(ATTRIBUTE.texcoord1, 2, gl.FLOAT, false, 0, 0);
      }
      const hasColors = p.colors.length > 0;
      if (hasColors) attribute(ATTRIBUTE.color, p.colors, 4);
      else gl.disableVertexAttribArray(ATTRIBUTE.color);
      const ib = gl.createBuffer()!;
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ib);
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, p.indices, gl.STATIC_DRAW);
      buffers.push(ib);
      gl.bindVertexArray(null);
      this.primitives.push({ vao, buffers, count: p.indices.length, material: p.material, worldFromModel: new Float32Array(p.worldFromModel), hasColors });
    }
    this.boundsMin = [...scene.boundsMin];
    this.boundsMax = [...scene.boundsMax];
    this.geometryVersion++;
    // Upload every texture now, on a scratch unit: creating one lazily inside draw()
    // would rebind whatever unit happened to be active (we lost the response lookup so).
    gl.activeTexture(gl.TEXTURE15);
    this.materials.forEach((m, i) => {
      const dropped = this.materialBindings(i, m).dropped;
      const warning = `material '${m.name}' has more distinct textures than the ${MATERIAL_UNITS.length} units a material gets: drawn without its ${dropped.join(', ')}`;
      if (dropped.length > 0 && !scene.warnings.includes(warning)) scene.warnings.push(warning);
    });
    gl.bindTexture(gl.TEXTURE_2D, null);
    gl.activeTexture(gl.TEXTURE0);
  }

  /** The uploaded texture of an image (made by setModel; white when missing or undecodable). */
  private texture(image: number, srgb: boolean): WebGLTexture {
    const bitmap = image >= 0 ? this.images[image] : null;
    if (!bitmap) return this.white;
    const key = `${image}:${srgb}`;
    let t = this.textures.get(key);
    if (!t) {
      const gl = this.gl;
      t = gl.createTexture()!;
      gl.bindTexture(gl.TEXTURE_2D, t);
      gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
      gl.texImage2D(gl.TEXTURE_2D, 0, srgb ? gl.SRGB8_ALPHA8 : gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, bitmap);
      gl.generateMipmap(gl.TEXTURE_2D);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
      this.textures.set(key, t);
    }
    return t;
  }

  // Packs a material's textures into MATERIAL_UNITS: slots with the same image, colour space
  // and sampler share a unit. Textures are uploaded here (setModel calls it for each material).
  private materialBindings(material: number, m: GltfMaterialData): MaterialBindings & { dropped: string[] } {
    const cached = this.bindings.get(material);
    if (cached) return { ...cached, dropped: [] };
    const units: MaterialBindings['units'] = [];
    const keys: string[] = [];
    const dropped: string[] = [];
    const slotTexture = Int32Array.from(SLOTS, (slot) => {
      const ref = m[slot];
      if (ref.image < 0 || !this.images[ref.image]) return -1;
      const srgb = slotIsSrgb(m, slot);
      const key = `${ref.image}:${srgb}:${ref.wrapS}:${ref.wrapT}:${ref.minFilter}:${ref.magFilter}`;
      let i = keys.indexOf(key);
      if (i < 0) {
        if (units.length === MATERIAL_UNITS.length) {
          dropped.push(slot.replace(/Texture$/, ' texture'));
          return -1;
        }
        i = units.push({ texture: this.texture(ref.image, srgb), sampler: this.sampler(ref) }) - 1;
        keys.push(key);
      }
      return i;
    });
    const b: MaterialBindings = { sets: Int32Array.from(SLOTS, (slot) => m[slot].texCoord), transforms: Float32Array.from(SLOTS.flatMap((slot) => m[slot].uvFromTexcoord)), slotTexture, units };
    this.bindings.set(material, b);
    return { ...b, dropped };
  }

  /**
   * The sampler object for a slot's glTF sampler (wrap and filter per texture, glTF 2.0
   * 3.8.4; the file's own enums are GL's). No filter named: trilinear, as three.js does.
   */
  private sampler(ref: GltfTextureRef): WebGLSampler {
    const gl = this.gl;
    const wraps: number[] = [gl.REPEAT, gl.CLAMP_TO_EDGE, gl.MIRRORED_REPEAT];
    const mins: number[] = [gl.NEAREST, gl.LINEAR, gl.NEAREST_MIPMAP_NEAREST, gl.LINEAR_MIPMAP_NEAREST, gl.NEAREST_MIPMAP_LINEAR, gl.LINEAR_MIPMAP_LINEAR];
    const wrapS = wraps.includes(ref.wrapS) ? ref.wrapS : gl.REPEAT;
    const wrapT = wraps.includes(ref.wrapT) ? ref.wrapT : gl.REPEAT;
    const min = mins.includes(ref.minFilter) ? ref.minFilter : gl.LINEAR_MIPMAP_LINEAR;
    const mag = ref.magFilter === gl.NEAREST ? gl.NEAREST : gl.LINEAR;
    const key = `${wrapS}:${wrapT}:${min}:${mag}`;
    let s = this.samplers.get(key);
    if (!s) {
      s = gl.createSampler()!;
      gl.samplerParameteri(s, gl.TEXTURE_WRAP_S, wrapS);
      gl.samplerParameteri(s, gl.TEXTURE_WRAP_T, wrapT);
      gl.samplerParameteri(s, gl.TEXTURE_MIN_FILTER, min);
      gl.samplerParameteri(s, gl.TEXTURE_MAG_FILTER, mag);
      this.samplers.set(key, s);
    }
    return s;
  }

  /** Draws into the bound framebuffer's current viewport, with depth testing; leaves the GL state as it was. */
  /**
   * Poses the model (an animation frame): each primitive's matrix, and the vertices of
   * the skinned or morphed ones (buffers 0-2: position, normal, tangent, as setModel made them).
   */
  setPose(pose: PrimitivePose): void {
    const gl = this.gl;
    this.geometryVersion++;
    this.primitives.forEach((prim, i) => {
      prim.worldFromModel = pose.worldFromModel[i] ?? prim.worldFromModel;
      const update = (buffer: number, data: Float32Array | null | undefined) => {
        if (!data) return;
        gl.bindBuffer(gl.ARRAY_BUFFER, prim.buffers[buffer]!);
        gl.bufferSubData(gl.ARRAY_BUFFER, 0, data);
      };
      update(0, pose.positions[i]);
      update(1, pose.normals[i]);
      update(2, pose.tangents[i]);
    });
    gl.bindBuffer(gl.ARRAY_BUFFER, null);
  }

  draw(d: DrawParams): void {
    withPassState(this.gl, this.state, () => {
      this.drawPrimitives(d);
      // Sampler objects override texture parameters: leave none bound for other passes.
      for (const unit of MATERIAL_UNITS) this.gl.bindSampler(unit, null);
    });
  }

  private drawPrimitives(d: DrawParams): void {
    const gl = this.gl;
    const diffuse = d.diffuse ?? 'irradiance-cube';
    const p = this.programs[diffuse];
    p.use();
    if (!d.keepDepth) gl.clear(gl.DEPTH_BUFFER_BIT);
    gl.uniformMatrix4fv(p.uniform('uClipFromWorld'), false, d.clipFromWorld);
    gl.uniform3fv(p.uniform('uCameraPosition'), d.cameraPosition);
    const bindTex = (unit: number, name: string, target: number, tex: WebGLTexture) => {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(target, tex);
      gl.uniform1i(p.uniform(name), unit);
    };
    gl.uniform1iv(p.uniform('uMaterialTexture[0]'), Int32Array.from(MATERIAL_UNITS));
    bindTex(7, 'uSpecularA', gl.TEXTURE_CUBE_MAP, d.a.lighting.specular);
    bindTex(8, 'uSpecularB', gl.TEXTURE_CUBE_MAP, d.b.lighting.specular);
    bindTex(9, 'uBrdfLut', gl.TEXTURE_2D, d.brdfLut);
    bindTex(10, 'uForwardResponse', gl.TEXTURE_2D, d.forwardResponse);
    if (diffuse === 'irradiance-cube') {
      bindTex(11, 'uIrradianceA', gl.TEXTURE_CUBE_MAP, d.a.lighting.irradiance.texture);
      bindTex(12, 'uIrradianceB', gl.TEXTURE_CUBE_MAP, d.b.lighting.irradiance.texture);
    } else {
      bindTex(11, 'uSh9A', gl.TEXTURE_2D, d.a.lighting.sh9.texture);
      bindTex(12, 'uSh9B', gl.TEXTURE_2D, d.b.lighting.sh9.texture);
    }
    bindTex(13, 'uMirrorA', gl.TEXTURE_CUBE_MAP, d.a.lighting.mirror);
    bindTex(14, 'uMirrorB', gl.TEXTURE_CUBE_MAP, d.b.lighting.mirror);
    p.bindUniformBlock('CompactSourcesA', 0);
    p.bindUniformBlock('CompactSourcesB', 1);
    gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, d.a.lighting.sources.buffer);
    gl.bindBufferBase(gl.UNIFORM_BUFFER, 1, d.b.lighting.sources.buffer);
    gl.uniform2f(p.uniform('uRadianceScale'), d.a.scale, d.b.scale);
    gl.uniform1f(p.uniform('uSpecularLevels'), d.a.lighting.levels);
    gl.uniform1f(p.uniform('uMixB'), d.mixB);
    gl.uniform1f(p.uniform('uExposureSeconds'), d.exposureSeconds);
    gl.uniform1i(p.uniform('uMultiScatter'), d.multiScatter === false ? 0 : 1);
    for (const prim of this.primitives) {
      const m = this.materials[prim.material] ?? DEFAULT_MATERIAL;
      const world = multiply(d.worldFromObject, prim.worldFromModel);
      gl.uniformMatrix4fv(p.uniform('uWorldFromModel'), false, world);
      gl.uniformMatrix3fv(p.uniform('uNormalFromModel'), false, normalMatrix(world));
      gl.uniform4fv(p.uniform('uBaseColorFactor'), m.baseColorFactor);
      gl.uniform1f(p.uniform('uMetallicFactor'), m.metallicFactor);
      gl.uniform1f(p.uniform('uRoughnessFactor'), m.roughnessFactor);
      const strength = m.emissiveStrength;
      gl.uniform3f(p.uniform('uEmissiveFactor'), m.emissiveFactor[0] * strength, m.emissiveFactor[1] * strength, m.emissiveFactor[2] * strength);
      gl.uniform1f(p.uniform('uNormalScale'), m.normalScale);
      gl.uniform1f(p.uniform('uOcclusionStrength'), m.occlusionStrength);
      gl.uniform1i(p.uniform('uAlphaMode'), ALPHA_MODE[m.alphaMode]);
      gl.uniform1f(p.uniform('uAlphaCutoff'), m.alphaCutoff);
      gl.uniform1i(p.uniform('uUnlit'), m.unlit ? 1 : 0);
      gl.uniform1f(p.uniform('uDielectricF0'), ((m.ior - 1) / (m.ior + 1)) ** 2);
      gl.uniform1f(p.uniform('uSpecularStrength'), m.specularStrength);
      gl.uniform3fv(p.uniform('uSpecularColorFactor'), m.specularColorFactor);
      gl.uniform1i(p.uniform('uSpecularGlossiness'), m.specularGlossiness ? 1 : 0);
      gl.uniform3fv(p.uniform('uSpecularFactor'), m.specularFactor);
      gl.uniform1f(p.uniform('uGlossinessFactor'), m.glossinessFactor);
      gl.uniform1f(p.uniform('uClearcoatFactor'), m.clearcoatFactor);
      gl.uniform1f(p.uniform('uClearcoatRoughnessFactor'), m.clearcoatRoughnessFactor);
      gl.uniform1f(p.uniform('uClearcoatNormalScale'), m.clearcoatNormalScale);
      gl.uniform3fv(p.uniform('uSheenColorFactor'), m.sheenColorFactor);
      gl.uniform1f(p.uniform('uSheenRoughnessFactor'), m.sheenRoughnessFactor);
      gl.uniform1f(p.uniform('uTransmissionFactor'), m.transmissionFactor);
      gl.uniform1f(p.uniform('uThicknessFactor'), m.thicknessFactor);
      gl.uniform1f(p.uniform('uAttenuationDistance'), m.attenuationDistance);
      gl.uniform3fv(p.uniform('uAttenuationColor'), m.attenuationColor);
      gl.uniform1f(p.uniform('uIor'), m.ior);
      // The model's scale per axis (world lengths of its basis): a volume's thickness is in mesh units.
      gl.uniform3f(p.uniform('uModelScale'), Math.hypot(world[0]!, world[1]!, world[2]!), Math.hypot(world[4]!, world[5]!, world[6]!), Math.hypot(world[8]!, world[9]!, world[10]!));
      const b = this.materialBindings(prim.material, m);
      gl.uniform1iv(p.uniform('uUvSet[0]'), b.sets);
      gl.uniformMatrix3fv(p.uniform('uUvTransform[0]'), false, b.transforms);
      gl.uniform1iv(p.uniform('uSlotTexture[0]'), b.slotTexture);
      MATERIAL_UNITS.forEach((unit, i) => {
        gl.activeTexture(gl.TEXTURE0 + unit);
        gl.bindTexture(gl.TEXTURE_2D, b.units[i]?.texture ?? this.white);
        gl.bindSampler(unit, b.units[i]?.sampler ?? null);
      });
      if (!prim.hasColors) gl.vertexAttrib4f(ATTRIBUTE.color, 1, 1, 1, 1); // the constant COLOR_0 (context state, not the VAO's)
      if (m.doubleSided) gl.disable(gl.CULL_FACE);
      else gl.enable(gl.CULL_FACE);
      if (m.alphaMode === 'BLEND') gl.enable(gl.BLEND);
      else gl.disable(gl.BLEND);
      gl.bindVertexArray(prim.vao);
      gl.drawElements(gl.TRIANGLES, prim.count, gl.UNSIGNED_INT, 0);
    }
    gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, null);
    gl.bindBufferBase(gl.UNIFORM_BUFFER, 1, null);
  }

  /**
   * The triangles alone with `program` (in use, its state set by the caller): its
   * uWorldFromModel set per primitive. Every material casts a full shadow (alpha is not read).
   */
  drawGeometry(program: Program, worldFromObject: Mat4): void {
    const gl = this.gl;
    for (const prim of this.primitives) {
      gl.uniformMatrix4fv(program.uniform('uWorldFromModel'), false, multiply(worldFromObject, prim.worldFromModel));
      gl.bindVertexArray(prim.vao);
      gl.drawElements(gl.TRIANGLES, prim.count, gl.UNSIGNED_INT, 0);
    }
  }

  /**
   * Debug, for tests: the share (0..1) of a width x height view that the object standing
   * on `anchor` covers, from its own mask (drawn into a target of its own and read back;
   * nothing occludes it in a replay, where the camera image is a backdrop). Alpha-masked
   * texels count as covered. A draw and a synchronous readback per call: the app calls
   * it only when automation asks (AppController.recordObjectCoverage).
   */
  coverage(clipFromWorld: Mat4, anchor: readonly number[], width: number, height: number): number {
    if (!this.loaded) return 0;
    const gl = this.gl;
    if (!this.mask || this.mask.width !== width || this.mask.height !== height) {
      this.disposeMask();
      const program = this.gpu.program('objectCoverageMask', MASK_FRAG, {}, MASK_VERT);
      const { renderbuffer, framebuffer } = createRenderbufferTarget(gl, width, height, gl.RGBA8);
      this.mask = { program, framebuffer, renderbuffer, width, height, pixels: new Uint8Array(width * height * 4) };
    }
    const m = this.mask;
    const worldFromObject = standingTransform({ min: this.boundsMin, max: this.boundsMax }, anchor);
    const clearColor = [...mirroredState(gl).clearColor];
    withPassState(gl, { blend: null, depthTest: false, cullFace: false, textureUnits: [] }, () => {
      gl.bindFramebuffer(gl.FRAMEBUFFER, m.framebuffer);
      gl.viewport(0, 0, width, height);
      gl.clearColor(0, 0, 0, 0);
      gl.clear(gl.COLOR_BUFFER_BIT);
      m.program.use();
      for (const prim of this.primitives) {
        gl.uniformMatrix4fv(m.program.uniform('uClipFromModel'), false, multiply(clipFromWorld, multiply(worldFromObject, prim.worldFromModel)));
        gl.bindVertexArray(prim.vao);
        gl.drawElements(gl.TRIANGLES, prim.count, gl.UNSIGNED_INT, 0);
      }
      const pack = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, null);
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, m.pixels);
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, pack);
    });
    gl.clearColor(clearColor[0]!, clearColor[1]!, clearColor[2]!, clearColor[3]!);
    let covered = 0;
    for (let i = 0; i < m.pixels.length; i += 4) if (m.pixels[i]! > 127) covered++;
    return covered / (width * height);
  }

  private disposeMask(): void {
    if (!this.mask) return;
    this.gl.deleteFramebuffer(this.mask.framebuffer);
    this.gl.deleteRenderbuffer(this.mask.renderbuffer);
    this.mask = null; // the program belongs to the GpuContext's cache
  }

  private disposeModel(): void {
    const gl = this.gl;
    for (const p of this.primitives) {
      gl.deleteVertexArray(p.vao);
      for (const b of p.buffers) gl.deleteBuffer(b);
    }
    this.primitives = [];
    for (const t of this.textures.values()) gl.deleteTexture(t);
    this.textures.clear();
    for (const sm of this.samplers.values()) gl.deleteSampler(sm);
    this.samplers.clear();
    this.bindings.clear();
    for (const b of this.images) b?.close();
    this.images = [];
  }

  dispose(): void {
    this.disposeModel();
    this.disposeMask();
    this.gl.deleteTexture(this.white);
  }
}
