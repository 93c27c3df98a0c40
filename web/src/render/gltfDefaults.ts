// glTF 2.0's defaults as lumicap's loader returns them (wasm-core/include/lumicap/gltf_model.h),
// for materials made in code (the material spheres) and primitives without one.
import type { GltfMaterialData, GltfPrimitiveData, GltfTextureRef } from '../core/lumicap_core';

/** An empty texture slot: no image, TEXCOORD_0, REPEAT, the renderer's filters, no transform. */
export const NO_TEXTURE: GltfTextureRef = { image: -1, texCoord: 0, wrapS: 10497, wrapT: 10497, minFilter: -1, magFilter: -1, uvFromTexcoord: [1, 0, 0, 0, 1, 0, 0, 0, 1] };

/** glTF 2.0's default material (3.9.6: a primitive without one), the base of made-up ones. */
export const DEFAULT_MATERIAL: GltfMaterialData = {
  name: 'default', baseColorFactor: [1, 1, 1, 1], baseColorTexture: NO_TEXTURE, metallicFactor: 1, roughnessFactor: 1,
  metallicRoughnessTexture: NO_TEXTURE, normalTexture: NO_TEXTURE, normalScale: 1, occlusionTexture: NO_TEXTURE, occlusionStrength: 1,
  emissiveTexture: NO_TEXTURE, emissiveFactor: [0, 0, 0], emissiveStrength: 1, ior: 1.5, unlit: false,
  specularStrength: 1, specularStrengthTexture: NO_TEXTURE, specularColorFactor: [1, 1, 1], specularColorTexture: NO_TEXTURE,
  specularGlossiness: false, specularFactor: [1, 1, 1], glossinessFactor: 1, alphaMode: 'OPAQUE', alphaCutoff: 0.5, doubleSided: false,
  clearcoatFactor: 0, clearcoatTexture: NO_TEXTURE, clearcoatRoughnessFactor: 0, clearcoatRoughnessTexture: NO_TEXTURE, clearcoatNormalTexture: NO_TEXTURE, clearcoatNormalScale: 1,
  sheenColorFactor: [0, 0, 0], sheenColorTexture: NO_TEXTURE, sheenRoughnessFactor: 0, sheenRoughnessTexture: NO_TEXTURE,
  transmissionFactor: 0, transmissionTexture: NO_TEXTURE, thicknessFactor: 0, thicknessTexture: NO_TEXTURE, attenuationDistance: 0, attenuationColor: [1, 1, 1],
};

/** A primitive made in code: placed by its own matrix, no skin, no morph targets. */
export const UNPOSED_PRIMITIVE: Pick<GltfPrimitiveData, 'node' | 'skin' | 'joints' | 'weights' | 'targetPositions' | 'targetNormals'> = {
  node: -1, skin: -1, joints: new Float32Array(0), weights: new Float32Array(0), targetPositions: [], targetNormals: [],
};
