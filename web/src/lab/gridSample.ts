// Reading a cube map at a fixed set of directions, as shading reads it: a stratified grid
// x grid per face (face texel centres of a grid-texel face), laid out (6 grid) x grid,
// sampled as shading reads them. The bench and the IBL tests compare these samples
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

const SPECULAR_SAMPLE_FRAG = `#version 300 es
precision highp float;
precision highp int;
#include "ggx.glsl"
uniform highp samplerCube uMirror;
uniform highp samplerCube uSpecular;
uniform highp samplerCube uIrradiance;
layout(std140) uniform CompactSources { vec4 uSources[2 * COMPACT_SOURCE_COUNT]; };
uniform float uLevels;
uniform float uGrid;
uniform float uRoughness;
uniform int uIrradianceRead;  // 1: irradiance / pi as the default diffuse read (pbrObject.frag), not specular
out vec4 outColour;
${GRID_DIRECTION}
#include "compactSources.glsl"
#include "specularRead.glsl"
void main() {
  vec3 dir = gridDirection(gl_FragCoord.xy, uGrid);
  vec3 residualIrradianceOverPi = textureLod(uIrradiance, dir, 0.0).rgb;
  if (uIrradianceRead != 0) {
    outColour = vec4(residualIrradianceOverPi + compactSourcesIrradianceOverPi(uSources, dir), 1.0);
    return;
  }
  outColour = vec4(readSpecularLight(uMirror, uSpecular, uSources, uLevels, dir, uRoughness, residualIrradianceOverPi), 1.0);
}`;

/** What shading reads specular light from (a ProbeLighting has these). */
export interface SpecularSource {
  mirror: WebGLTexture;
  specular: WebGLTexture;
  /** The residual's irradiance / pi cube: the read's r = 1 node (specularRead.glsl). */
  irradiance: { texture: WebGLTexture };
  /** The compact sources' lights (shaders/chunks/compactSources.glsl), in a uniform buffer. */
  sources: { buffer: WebGLBuffer };
  levels: number;
}

/**
 * Reads prefiltered specular light at the grid's directions at one roughness, as shading
 * reads it (specularRead.glsl), or (roughness null) irradiance / pi as the default diffuse
 * read does: the irradiance cube plus the compact sources' cosine lobes.
 */
export class GridSamplePass extends FullscreenPass {
  constructor(gpu: GpuContext) {
    super(gpu, 'specularGridSample', SPECULAR_SAMPLE_FRAG, { blend: null, textureUnits: [0, 1, 2] });
  }

  sample(source: SpecularSource, grid: number, roughness: number | null, target: { framebuffer: WebGLFramebuffer }): Float32Array {
    const gl = this.gl;
    const out = new Float32Array(6 * grid * grid * 4);
    this.withState((p) => {
      this.bindTexture(0, gl.TEXTURE_CUBE_MAP, source.mirror, 'uMirror');
      this.bindTexture(1, gl.TEXTURE_CUBE_MAP, source.specular, 'uSpecular');
      this.bindTexture(2, gl.TEXTURE_CUBE_MAP, source.irradiance.texture, 'uIrradiance');
      p.bindUniformBlock('CompactSources', 0);
      gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, source.sources.buffer);
      gl.uniform1f(p.uniform('uLevels'), source.levels);
      gl.uniform1f(p.uniform('uGrid'), grid);
      gl.uniform1f(p.uniform('uRoughness'), roughness ?? 1);
      gl.uniform1i(p.uniform('uIrradianceRead'), roughness === null ? 1 : 0);
      this.drawInto(target.framebuffer, [0, 0, 6 * grid, grid]);
      gl.readPixels(0, 0, 6 * grid, grid, gl.RGBA, gl.FLOAT, out);
      gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, null);
    });
    return out;
  }
}

/** Light read at the grid's directions at each roughness (null: irradiance / pi, see GridSamplePass.sample): one float RGBA (6 grid) x grid image each. */
export function sampleSpecularGrid(gpu: GpuContext, source: SpecularSource, grid: number, roughness: ReadonlyArray<number | null>): Float32Array[] {
  const gl = gpu.gl;
  const pass = new GridSamplePass(gpu);
  const target = createFloatTarget2D(gl, 6 * grid, grid);
  const out = roughness.map((r) => pass.sample(source, grid, r, target));
  pass.dispose();
  gl.deleteTexture(target.texture);
  gl.deleteFramebuffer(target.framebuffer);
  return out;
}

/** Irradiance / pi at the grid's directions as the default diffuse read gives it (one float RGBA (6 grid) x grid image). */
export function sampleIrradianceGrid(gpu: GpuContext, source: SpecularSource, grid: number): Float32Array {
  return sampleSpecularGrid(gpu, source, grid, [null])[0]!;
}
