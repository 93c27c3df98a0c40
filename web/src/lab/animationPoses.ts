// A glTF model's vertices posed at a time of one of its animations, two ways, for the
// animation e2e test (e2e/gltf-animation.spec.ts):
//  - lumicap: the core's loader and GltfAnimator (render/gltfAnimation.ts);
//  - three.js, the independent reference: GLTFLoader, AnimationMixer.setTime, and each
//    mesh's getVertexPosition (morph targets, then SkinnedMesh.applyBoneTransform) moved
//    to the scene by its matrixWorld.
// Both give scene-space positions (before any placement), one array per drawn primitive.
import { AnimationMixer, type Mesh, Vector3 } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { LumicapCoreModule } from '../core/lumicap_core';
import { GltfAnimator } from '../render/gltfAnimation';
import { loadGltfAsset } from '../render/gltfAsset';

export interface PosedModel {
  clips: string[];
  /** Scene-space xyz per vertex, per primitive. */
  primitives: Float32Array[];
}

export async function posedWithLumicap(core: LumicapCoreModule, url: string, clip: number, seconds: number): Promise<PosedModel> {
  const scene = await loadGltfAsset(core, url);
  const animator = new GltfAnimator(scene);
  const pose = animator.pose(clip, seconds);
  const primitives = scene.primitives.map((p, i) => {
    const src = pose.positions[i] ?? p.positions;
    const m = pose.worldFromModel[i]!;
    const out = new Float32Array(src.length);
    for (let v = 0; v < src.length; v += 3) {
      const x = src[v]!, y = src[v + 1]!, z = src[v + 2]!;
      out[v] = m[0]! * x + m[4]! * y + m[8]! * z + m[12]!;
      out[v + 1] = m[1]! * x + m[5]! * y + m[9]! * z + m[13]!;
      out[v + 2] = m[2]! * x + m[6]! * y + m[10]! * z + m[14]!;
    }
    return out;
  });
  return { clips: animator.clips.map((c) => c.name), primitives };
}

export async function posedWithThree(url: string, clip: number, seconds: number): Promise<PosedModel> {
  const gltf = await new GLTFLoader().loadAsync(new URL(url, location.href).href);
  const mixer = new AnimationMixer(gltf.scene);
  const animation = gltf.animations[clip];
  if (!animation) throw new Error(`three.js found no animation ${clip}`);
  mixer.clipAction(animation).play();
  mixer.setTime(seconds);
  gltf.scene.updateMatrixWorld(true);
  const primitives: Float32Array[] = [];
  const v = new Vector3();
  gltf.scene.traverse((o) => {
    const mesh = o as Mesh;
    if (!mesh.isMesh) return;
    const count = mesh.geometry.getAttribute('position').count;
    const out = new Float32Array(3 * count);
    for (let i = 0; i < count; i++) {
      mesh.getVertexPosition(i, v).applyMatrix4(mesh.matrixWorld);
      out[3 * i] = v.x;
      out[3 * i + 1] = v.y;
      out[3 * i + 2] = v.z;
    }
    primitives.push(out);
  });
  return { clips: gltf.animations.map((a) => a.name), primitives };
}
