// Light the camera could not measure (beyond the thesis): after a build's extraction,
// which channels of which texels were clipped in every image that saw them (the
// accumulation's counts of unclipped values, projectAccumulate.frag target 2), and the
// core's estimate of each clipped source (wasm-core clipped_sources.h: the Buie et al.
// 2003 sunshape fitted to the unclipped surround), written into the probe's map before
// its IBL, so the prefilter, the irradiance and SH9 include it.
//
// Cost: only after a build. The counts (6 faces) always and, with 'estimate', the map
// come from the extraction's read-back (extractionReadback.ts: fenced by default, so
// the extraction's frame does not wait); the core's estimate runs only when something
// is clipped.
import type { ClippedSource, LumicapCoreModule } from '../core/lumicap_core';
import { type LayeredTarget, uploadCubeFaces } from '../gpu/targets';

/** 'estimate' (ours): clipped sources modelled; 'off': the clip level stays (the thesis). */
export type ClippedSourceMode = 'estimate' | 'off';

export interface ClippedSourcesOfBuild {
  /** Per texel (face-major, row-major per face), bit c: channel c was clipped in every image that saw it. */
  flags: Uint8Array;
  /** Texels with any channel clipped. */
  clippedTexels: number;
  /** Per texel, 1 where at least one image of this build saw it (its judgement of the texel stands). */
  seen: Uint8Array;
  /** The regions and their estimates, largest first (empty when nothing is clipped or mode 'off'). */
  sources: ClippedSource[];
  /**
   * The texels the estimate wrote (indices as in `flags`) and their RGB, or null when it
   * wrote none. Written with coverage 0 (an estimate is not data for later fills), so a
   * later extraction without the source in its own images (a refill, a rebuild after
   * eviction) would lose it: the session writes the patch again (applyClippedPatch).
   */
  patch: { texels: Uint32Array; rgb: Float32Array } | null;
}

/** Clip flags from the six faces of unclipped counts (RGB per channel, A images). */
export function clipFlags(counts: readonly Float32Array[], faceSize: number): { flags: Uint8Array; clippedTexels: number; seen: Uint8Array } {
  const texels = faceSize * faceSize;
  const flags = new Uint8Array(6 * texels);
  const seen = new Uint8Array(6 * texels);
  let clippedTexels = 0;
  for (let f = 0; f < 6; f++) {
    const c = counts[f]!;
    for (let t = 0; t < texels; t++) {
      const k = t * 4;
      if (!(c[k + 3]! > 0)) continue;
      seen[f * texels + t] = 1;
      const bits = (c[k]! < 0.5 ? 1 : 0) | (c[k + 1]! < 0.5 ? 2 : 0) | (c[k + 2]! < 0.5 ? 4 : 0);
      flags[f * texels + t] = bits;
      if (bits) clippedTexels++;
    }
  }
  return { flags, clippedTexels, seen };
}

/**
 * Marks the build's clipped texels and, with mode 'estimate', writes the estimate into
 * level 0 of `radiance` (the probe's map, just extracted; its mips are made by the IBL
 * step after). Unclipped texels are never changed. `unclippedCounts` and `radianceFaces`
 * (asked for only when something is clipped) are the build's read-back of the counts'
 * and the map's six faces.
 */
export function estimateClippedSources(
  gl: WebGL2RenderingContext,
  core: LumicapCoreModule,
  unclippedCounts: readonly Float32Array[],
  radianceFaces: () => readonly Float32Array[],
  radiance: LayeredTarget,
  mode: ClippedSourceMode,
): ClippedSourcesOfBuild {
  const n = radiance.size;
  const { flags, clippedTexels, seen } = clipFlags(unclippedCounts, n);
  if (mode === 'off' || clippedTexels === 0) return { flags, clippedTexels, seen, sources: [], patch: null };
  const faces = radianceFaces();
  const rgba = new Float32Array(6 * n * n * 4);
  faces.forEach((face, f) => rgba.set(face, f * n * n * 4));
  const r = core.estimateClippedSources(rgba, flags, n, {});
  if (r.error || !r.rgba || !r.sources) throw new Error(`clipped sources: ${r.error ?? 'no result'}`);
  const out = r.rgba;
  const texels: number[] = [];
  const rgb: number[] = [];
  for (let k = 0; k < 6 * n * n; k++) {
    const q = k * 4;
    if (out[q] !== rgba[q] || out[q + 1] !== rgba[q + 1] || out[q + 2] !== rgba[q + 2]) texels.push(k), rgb.push(out[q]!, out[q + 1]!, out[q + 2]!);
  }
  if (texels.length === 0) return { flags, clippedTexels, seen, sources: r.sources, patch: null };
  uploadCubeFaces(gl, radiance, faces.map((_, f) => out.subarray(f * n * n * 4, (f + 1) * n * n * 4)));
  return { flags, clippedTexels, seen, sources: r.sources, patch: { texels: Uint32Array.from(texels), rgb: Float32Array.from(rgb) } };
}

/**
 * What a probe keeps after an extraction, given the estimate it kept from earlier builds
 * (`kept`) and this extraction's (`now`): a new estimate replaces the kept one. Without
 * one, the kept estimate survives only on texels no image of this build saw (a refill,
 * a rebuild after its images were evicted): where this build's images looked, their
 * judgement stands, whether unclipped data or a region the estimator now refuses with
 * more images than the earlier build had. (Rewriting the kept patch everywhere, as
 * before, let one early false source outlive every later build that saw through it.)
 * `reapply` is the part of the kept patch to write into the new map, or null.
 */
export function carryClippedSources(kept: ClippedSourcesOfBuild | null, now: ClippedSourcesOfBuild): { record: ClippedSourcesOfBuild; reapply: NonNullable<ClippedSourcesOfBuild['patch']> | null } {
  if (now.patch || !kept?.patch) return { record: now, reapply: null };
  const texels: number[] = [];
  const rgb: number[] = [];
  kept.patch.texels.forEach((k, q) => {
    if (now.seen[k]) return;
    texels.push(k);
    rgb.push(kept.patch!.rgb[q * 3]!, kept.patch!.rgb[q * 3 + 1]!, kept.patch!.rgb[q * 3 + 2]!);
  });
  if (texels.length === 0) return { record: now, reapply: null };
  const reapply = { texels: Uint32Array.from(texels), rgb: Float32Array.from(rgb) };
  // The flags and sources shown stay the kept build's (this one saw none of the region's estimate).
  return { record: { ...kept, patch: reapply }, reapply };
}

/** Writes an earlier estimate's texels into level 0 of `radiance` again (RGB, coverage 0). */
export function applyClippedPatch(gl: WebGL2RenderingContext, radiance: LayeredTarget, patch: NonNullable<ClippedSourcesOfBuild['patch']>): void {
  const n = radiance.size;
  const previous = gl.getParameter(gl.TEXTURE_BINDING_CUBE_MAP) as WebGLTexture | null;
  gl.bindTexture(gl.TEXTURE_CUBE_MAP, radiance.texture);
  const texel = new Float32Array(4);
  patch.texels.forEach((k, q) => {
    const face = Math.floor(k / (n * n));
    const t = k % (n * n);
    texel.set([patch.rgb[q * 3]!, patch.rgb[q * 3 + 1]!, patch.rgb[q * 3 + 2]!, 0]);
    gl.texSubImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, 0, t % n, Math.floor(t / n), 1, 1, gl.RGBA, gl.FLOAT, texel);
  });
  gl.bindTexture(gl.TEXTURE_CUBE_MAP, previous);
}
