// GLSL sources live in shaders/; passes pull shared functions from shaders/chunks/
// with `#include "name.glsl"`, expanded here at program creation.
const chunks = import.meta.glob('../../../shaders/chunks/*.glsl', { query: '?raw', import: 'default', eager: true }) as Record<string, string>;

const byName = new Map(Object.entries(chunks).map(([path, src]) => [path.slice(path.lastIndexOf('/') + 1), src]));

export function expandIncludes(source: string, depth = 0): string {
  if (depth > 8) throw new Error('shader #include nesting is deeper than 8: a cycle?');
  return source.replace(/^#include "([^"]+)"\s*$/gm, (_, name: string) => {
    const chunk = byName.get(name);
    if (chunk === undefined) throw new Error(`shader chunk '${name}' does not exist in shaders/chunks/`);
    return expandIncludes(chunk, depth + 1);
  });
}
