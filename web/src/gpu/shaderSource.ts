// GLSL sources live in shaders/; passes pull shared functions from shaders/chunks/ with
// `#include "name.glsl"`, and every program gets the shared constants (shaderConstants.ts)
// plus its own as #defines right after `#version`. The chunks are imported one by one
// (not globbed) so any bundler that reads `?raw` can build a pass (the e2e camera shim
// is bundled by esbuild).
import camera from '../../../shaders/chunks/camera.glsl?raw';
import compactSources from '../../../shaders/chunks/compactSources.glsl?raw';
import cubeFace from '../../../shaders/chunks/cubeFace.glsl?raw';
import equirect from '../../../shaders/chunks/equirect.glsl?raw';
import fillPrior from '../../../shaders/chunks/fillPrior.glsl?raw';
import ggx from '../../../shaders/chunks/ggx.glsl?raw';
import hash from '../../../shaders/chunks/hash.glsl?raw';
import quat from '../../../shaders/chunks/quat.glsl?raw';
import radiometry from '../../../shaders/chunks/radiometry.glsl?raw';
import response from '../../../shaders/chunks/response.glsl?raw';
import shadowSpace from '../../../shaders/chunks/shadowSpace.glsl?raw';
import sh9 from '../../../shaders/chunks/sh9.glsl?raw';
import specularRead from '../../../shaders/chunks/specularRead.glsl?raw';
import { SHADER_CONSTANTS, type ShaderDefines } from './shaderConstants';

const CHUNKS: ReadonlyMap<string, string> = new Map(
  Object.entries({ camera, compactSources, cubeFace, equirect, fillPrior, ggx, hash, quat, radiometry, response, shadowSpace, sh9, specularRead }).map(([name, src]) => [`${name}.glsl`, src]),
);

export function expandIncludes(source: string, depth = 0): string {
  if (depth > 8) throw new Error('shader #include nesting is deeper than 8: a cycle?');
  return source.replace(/^#include "([^"]+)"\s*$/gm, (_, name: string) => {
    const chunk = CHUNKS.get(name);
    if (chunk === undefined) throw new Error(`shader chunk '${name}' does not exist in shaders/chunks/ (or is not listed in gpu/shaderSource.ts)`);
    return expandIncludes(chunk, depth + 1);
  });
}

function defineLines(extraDefines: ShaderDefines): string {
  return Object.entries({ ...SHADER_CONSTANTS, ...extraDefines })
    .map(([name, value]) => `#define ${name} ${value}`)
    .join('\n');
}

/** A shader body for another renderer (three.js adds its own #version): defines, then the includes expanded. */
export function shaderBody(source: string, extraDefines: ShaderDefines = {}): string {
  return `${defineLines(extraDefines)}\n${expandIncludes(source)}`;
}

/** The source as compiled: includes expanded, the shared and extra defines after `#version`. */
export function shaderSource(source: string, extraDefines: ShaderDefines = {}): string {
  const expanded = expandIncludes(source);
  const version = /^#version[^\n]*\n/.exec(expanded);
  if (!version) throw new Error('shader source must start with a #version line');
  return `${version[0]}${defineLines(extraDefines)}\n${expanded.slice(version[0].length)}`;
}
