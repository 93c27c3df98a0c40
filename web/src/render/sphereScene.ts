// UV spheres as glTF-shaped scene data (what the core's loader returns), for the white
// furnace test and the evaluation's material spheres: no file, exact normals and tangents.
import type { GltfMaterialData, GltfSceneData } from '../core/lumicap_core';
import { DEFAULT_MATERIAL, UNPOSED_PRIMITIVE } from './gltfDefaults';

export interface SphereSpec {
  center: readonly [number, number, number];
  radius: number;
  baseColor: readonly [number, number, number];
  metallic: number;
  roughness: number;
}

function material(s: SphereSpec, index: number): GltfMaterialData {
  return { ...DEFAULT_MATERIAL, name: `sphere ${index}`, baseColorFactor: [s.baseColor[0], s.baseColor[1], s.baseColor[2], 1], metallicFactor: s.metallic, roughnessFactor: s.roughness };
}

export function sphereScene(spheres: readonly SphereSpec[], rings = 48, segments = 96): GltfSceneData {
  const lo: [number, number, number] = [Infinity, Infinity, Infinity];
  const hi: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  const primitives = spheres.map((s, index) => {
    const pos: number[] = [];
    const nrm: number[] = [];
    const tan: number[] = [];
    const uv: number[] = [];
    const idx: number[] = [];
    for (let r = 0; r <= rings; r++) {
      const th = (r / rings) * Math.PI;
      for (let k = 0; k <= segments; k++) {
        const ph = (k / segments) * 2 * Math.PI;
        const n = [Math.sin(th) * Math.cos(ph), Math.cos(th), Math.sin(th) * Math.sin(ph)];
        nrm.push(...n);
        for (let c = 0; c < 3; c++) pos.push(s.center[c]! + s.radius * n[c]!);
        tan.push(-Math.sin(ph), 0, Math.cos(ph), 1);
        uv.push(k / segments, r / rings);
      }
    }
    for (let r = 0; r < rings; r++) {
      for (let k = 0; k < segments; k++) {
        const a = r * (segments + 1) + k;
        const b = a + segments + 1;
        idx.push(a, a + 1, b, b, a + 1, b + 1);
      }
    }
    for (let c = 0; c < 3; c++) {
      lo[c] = Math.min(lo[c]!, s.center[c]! - s.radius);
      hi[c] = Math.max(hi[c]!, s.center[c]! + s.radius);
    }
    return {
      positions: new Float32Array(pos), normals: new Float32Array(nrm), tangents: new Float32Array(tan), texcoords: new Float32Array(uv),
      texcoords1: new Float32Array(0), colors: new Float32Array(0), indices: new Uint32Array(idx), material: index, worldFromModel: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], tangentsDerived: false, ...UNPOSED_PRIMITIVE,
    };
  });
  return { error: '', warnings: [], images: [], nodes: [], skins: [], animations: [], boundsMin: lo, boundsMax: hi, primitives, materials: spheres.map(material) };
}
