// The shaders' cube-face mapping evaluated on the GPU, for the test that compares it with
// the TypeScript and C++ copies: pixel (x, y) of a (6 n) x n RGBA32F target holds
// cubeFaceDirection(face = x / n, s, t) at the texel centres of an n-texel face.
import { FullscreenPass } from '../gpu/fullscreenPass';
import type { GpuContext } from '../gpu/gpuContext';
import { createFloatTarget2D } from '../gpu/targets';

const FRAG = `#version 300 es
precision highp float;
#include "cubeFace.glsl"
uniform float uFaceSize;
out vec4 outDirection;
void main() {
  int face = int(floor(gl_FragCoord.x / uFaceSize));
  vec2 st = vec2(mod(gl_FragCoord.x, uFaceSize), gl_FragCoord.y) * (2.0 / uFaceSize) - 1.0;
  outDirection = vec4(cubeFaceDirection(face, st.x, st.y), 1.0);
}`;

export class CubeFaceProbePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'cubeFaceProbe', FRAG, { blend: null, textureUnits: [] });
  }

  /** Directions of every texel centre of n-texel faces: [face][j][i] -> xyz, row-major per face. */
  run(n: number): Float32Array {
    const gl = this.gl;
    const target = createFloatTarget2D(gl, 6 * n, n);
    const out = new Float32Array(6 * n * n * 4);
    this.withState((p) => {
      gl.uniform1f(p.uniform('uFaceSize'), n);
      this.drawInto(target.framebuffer, [0, 0, 6 * n, n]);
      gl.readPixels(0, 0, 6 * n, n, gl.RGBA, gl.FLOAT, out);
    });
    gl.deleteTexture(target.texture);
    gl.deleteFramebuffer(target.framebuffer);
    return out;
  }
}

const SPECULAR_LOD_FRAG = `#version 300 es
precision highp float;
precision highp int;
#include "cubeFace.glsl"
#include "ggx.glsl"
#include "compactSources.glsl"
#include "specularRead.glsl"
uniform float uLevels;
uniform float uCount;
out vec4 outLod;
void main() {
  float r = floor(gl_FragCoord.x) / (uCount - 1.0);
  outLod = vec4(specularLod(r, uLevels), r, 0.0, 1.0);
}`;

/** The shaders' roughness-to-LOD mapping (specularRead.glsl) at r = i / (count - 1): [lod, r] pairs. */
export class SpecularLodProbePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'specularLodProbe', SPECULAR_LOD_FRAG, { blend: null, textureUnits: [] });
  }

  run(count: number, levels: number): Float32Array {
    const gl = this.gl;
    const target = createFloatTarget2D(gl, count, 1);
    const out = new Float32Array(count * 4);
    this.withState((p) => {
      gl.uniform1f(p.uniform('uLevels'), levels);
      gl.uniform1f(p.uniform('uCount'), count);
      this.drawInto(target.framebuffer, [0, 0, count, 1]);
      gl.readPixels(0, 0, count, 1, gl.RGBA, gl.FLOAT, out);
    });
    gl.deleteTexture(target.texture);
    gl.deleteFramebuffer(target.framebuffer);
    return out;
  }
}
