// Reading a cube map at a fixed set of directions, as shading reads it: a stratified grid
// x grid per face (face texel centres of a grid-texel face), laid out (6 grid) x grid,
// sampled trilinearly at a chosen LOD. The bench and the IBL tests compare these samples
// with brute-force references at the same directions (texelDirection(f, i, j, grid)).
import { FullscreenPass } from '../gpu/fullscreenPass';
import type { GpuContext } from '../gpu/gpuContext';
import { createFloatTarget2D } from '../gpu/targets';

// The direction of pixel (x, y) of a (6 grid) x grid target: face x / grid, texel
// (x mod grid, y), from the injected face table (shaders/chunks/cubeFace.glsl).
export const GRID_DIRECTION = `
#include "cubeFace.glsl"
vec3 gridDirection(vec2 fragCoord, float grid) {
  int face = int(floor(fragCoord.x / grid));
  float s = 2.0 * mod(fragCoord.x, grid) / grid - 1.0;
  float t = 2.0 * fragCoord.y / grid - 1.0;
  return normalize(cubeFaceDirection(face, s, t));
}`;

const OURS_SAMPLE_FRAG = `#version 300 es
precision highp float;
uniform highp samplerCube uSpecular;
uniform float uGrid;
uniform float uLevel;
out vec4 outColour;
${GRID_DIRECTION}
void main() { outColour = vec4(textureLod(uSpecular, gridDirection(gl_FragCoord.xy, uGrid), uLevel).rgb, 1.0); }`;

/** Reads a prefiltered cube at the grid's directions at one LOD, as shading reads it (trilinear). */
export class GridSamplePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'prefilterBenchSample', OURS_SAMPLE_FRAG, { blend: null, textureUnits: [0] });
  }

  sample(specular: WebGLTexture, grid: number, lod: number, target: { framebuffer: WebGLFramebuffer }): Float32Array {
    const gl = this.gl;
    const out = new Float32Array(6 * grid * grid * 4);
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, specular, 'uSpecular');
      gl.uniform1f(p.uniform('uGrid'), grid);
      gl.uniform1f(p.uniform('uLevel'), lod);
      this.drawInto(target.framebuffer, [0, 0, 6 * grid, grid]);
      gl.readPixels(0, 0, 6 * grid, grid, gl.RGBA, gl.FLOAT, out);
    });
    return out;
  }
}


/** The cube read at the grid's directions at each LOD (one float RGBA (6 grid) x grid image per LOD). */
export function sampleCubeGrid(gpu: GpuContext, cube: WebGLTexture, grid: number, lods: readonly number[]): Float32Array[] {
  const gl = gpu.gl;
  const pass = new GridSamplePass(gpu);
  const target = createFloatTarget2D(gl, 6 * grid, grid);
  const out = lods.map((lod) => pass.sample(cube, grid, lod, target));
  pass.dispose();
  gl.deleteTexture(target.texture);
  gl.deleteFramebuffer(target.framebuffer);
  return out;
}
