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
