// `npm run bench`'s prefilter comparison, in the page: our GGX prefilter (filtered
// importance sampling, iblPasses.ts) against three.js PMREMGenerator.fromCubemap on the
// same HDR cube map, each in its own WebGL2 context of the same page. Loaded on demand
// (a separate chunk) so three's renderer never weighs on the app.
//
// Timing: median of `repetitions` runs after one warm-up, ours and PMREM's interleaved;
// each run ends with gl.finish() and a one-texel readback of the result, so the GPU work is
// complete when the clock stops.
// Quality: both results sampled at the same directions (a stratified `grid` x `grid` per
// face) at roughness 0.2 .. 1.0, for the caller to compare with the brute-force reference.
import {
  CubeTexture, DataTexture, FloatType, LinearFilter, LinearSRGBColorSpace, Mesh, NoToneMapping, OrthographicCamera, PMREMGenerator,
  PlaneGeometry, RGBAFormat, Scene, ShaderMaterial, WebGLRenderTarget, WebGLRenderer, type WebGLCubeRenderTarget,
} from 'three';
import type { Panorama } from '../common/panorama';
import type { GpuContext } from '../gpu/gpuContext';
import { EquirectToCubePass } from '../gpu/passes/equirectToCube';
import { shaderBody } from '../gpu/shaderSource';
import { createCubeTarget, disposeTarget, readFace } from '../gpu/targets';
import { type CompactSourceMode, DEFAULT_MIP_CHAIN, IblProcessor, type MipChain, SPECULAR_LEVELS, specularCubeSize } from '../ibl/iblProcessor';
import { finishWithReadback } from './benchPage';
import { GRID_DIRECTION, sampleSpecularGrid } from './gridSample';

// The roughnesses at which both prefilters are read, as shading reads them (ours at
// specularLod, between two of its levels at most of them; PMREM at three's roughnessToMip).
export const BENCH_ROUGHNESS = [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];

// three compiles ShaderMaterial as GLSL ES 3.00 with gl_FragColor mapped to its output
// (our defines and includes expanded first: shaderBody).
const PMREM_SAMPLE_FRAG = shaderBody(`
precision highp float;
uniform samplerCube envMap;
uniform float grid;
uniform float lod;
${GRID_DIRECTION}
void main() {
  vec3 d = gridDirection(gl_FragCoord.xy, grid);
  // PMREM of a CubeTexture holds the input mirrored in x (three's cube-texture convention).
  gl_FragColor = vec4(textureLod(envMap, vec3(-d.x, d.y, d.z), lod).rgb, 1.0);
}`);

export interface PrefilterTiming {
  medianMs: number;
  samplesMs: number[];
}

export interface PrefilterBenchResult {
  size: number;
  /** The source cube map's faces (float RGBA; the half-float values both methods get). */
  sourceFaces: Float32Array[];
  grid: number;
  /** stagesMs: median time of each stage of ours (mips, sources, level 0, ..), run one at a time. */
  ours: PrefilterTiming & { samples: Float32Array[]; outputSize: number; stagesMs: Record<string, number> };
  oursIbl: PrefilterTiming;
  pmrem: PrefilterTiming & { samples: Float32Array[]; outputSize: number };
}

function median(v: number[]): number {
  const s = [...v].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)]!;
}

/**
 * Times each run function `repetitions` times, interleaved (a, b, c, a, b, c, ..) after
 * one warm-up each (shader compilation, allocation), so a slow spell of the machine
 * (SwiftShader shares 2 cores with the page) weighs on every method alike: run one after
 * the other, medians of the same code varied by up to 40% between runs.
 */
function timeInterleaved(repetitions: number, runs: Array<() => void>): PrefilterTiming[] {
  for (const run of runs) run();
  const samples = runs.map(() => [] as number[]);
  for (let k = 0; k < repetitions; k++) {
    runs.forEach((run, i) => {
      const t0 = performance.now();
      run();
      samples[i]!.push(performance.now() - t0);
    });
  }
  return samples.map((samplesMs) => ({ medianMs: median(samplesMs), samplesMs }));
}

export function benchPrefilter(gpu: GpuContext, panorama: Panorama, size: number, repetitions: number, grid: number, mipChain: MipChain = DEFAULT_MIP_CHAIN, compactSources: CompactSourceMode = 'lights'): PrefilterBenchResult {
  const gl = gpu.gl;
  // The source: a half-float cube from the panorama, as a probe's radiance map is.
  const radiance = createCubeTarget(gl, size, gl.RGBA16F, 'bench radiance', Math.log2(size) + 1);
  const toCube = new EquirectToCubePass(gpu, panorama);
  toCube.run(radiance);
  toCube.dispose();
  const sourceFaces = [0, 1, 2, 3, 4, 5].map((f) => readFace(gl, radiance, f));

  // Ours: the mip chain plus every prefilter level, as after a build.
  const outputSize = specularCubeSize(size);
  const levels = Math.min(SPECULAR_LEVELS, Math.log2(outputSize) + 1);
  const finishOurs = (texture: WebGLTexture) => finishWithReadback(gl, texture, levels - 1);
  const ibl = new IblProcessor(gpu, mipChain, compactSources);
  let lighting = ibl.process(radiance, null);
  // Ours: the mip chain, the compact sources, every prefilter level and the irradiance cube (the read's r = 1 node), as after a build.
  const runOurs = () => {
    ibl.specularOnly(radiance, lighting);
    finishOurs(lighting.specular);
  };
  // All of our IBL after a build (mips, SH9, irradiance cube, prefilter), for reference.
  const runOursIbl = () => {
    lighting = ibl.process(radiance, lighting);
    finishOurs(lighting.specular);
  };
  // Where our time goes: each stage finished before the next starts (so the stages sum to
  // a little more than the run above, which lets the GPU overlap them).
  const stageSamples = new Map<string, number[]>();
  const runOursByStage = () => {
    let t0 = performance.now();
    ibl.specularOnly(radiance, lighting, (stage) => {
      finishOurs(lighting.specular); // a readback waits for the GPU (gl.finish alone does not in Chromium)
      const t1 = performance.now();
      stageSamples.set(stage, [...(stageSamples.get(stage) ?? []), t1 - t0]);
      t0 = t1;
    });
    finishOurs(lighting.specular);
  };

  // three.js: the same values as a float CubeTexture, in its own renderer and context.
  const canvas = document.createElement('canvas');
  canvas.width = 6 * grid;
  canvas.height = grid;
  const renderer = new WebGLRenderer({ canvas, antialias: false, alpha: false });
  renderer.toneMapping = NoToneMapping;
  const images = sourceFaces.map((f) => new DataTexture(f, size, size, RGBAFormat, FloatType));
  const cube = new CubeTexture(images as never);
  cube.format = RGBAFormat;
  cube.type = FloatType;
  cube.minFilter = LinearFilter;
  cube.magFilter = LinearFilter;
  cube.generateMipmaps = false;
  cube.colorSpace = LinearSRGBColorSpace;
  cube.needsUpdate = true;
  renderer.initTexture(cube); // upload outside the clock, as ours is already on the GPU
  const pmremGenerator = new PMREMGenerator(renderer);
  pmremGenerator.compileCubemapShader();
  const three = renderer.getContext() as WebGL2RenderingContext;
  const half = new Uint16Array(4);
  let result: WebGLCubeRenderTarget | null = null;
  const runPmrem = () => {
    result?.dispose();
    result = pmremGenerator.fromCubemap(cube);
    three.finish();
    renderer.readRenderTargetPixels(result as never, 0, 0, 1, 1, half, 0); // face 0 of the cube target
  };

  const [ours, oursIbl, pmrem] = timeInterleaved(repetitions, [runOurs, runOursIbl, runPmrem, runOursByStage]) as [PrefilterTiming, PrefilterTiming, PrefilterTiming];
  const oursStagesMs = Object.fromEntries([...stageSamples].map(([stage, v]) => [stage, median(v.slice(1))])); // less the warm-up

  // Sample ours at the grid directions, as shading reads each roughness.
  const oursSamples = sampleSpecularGrid(gpu, lighting, grid, BENCH_ROUGHNESS);
  ibl.release(lighting);
  ibl.dispose();
  disposeTarget(gl, radiance);

  const pmremTarget = result as unknown as WebGLCubeRenderTarget;
  const maxLod = pmremTarget.texture.mipmaps.length - 1;
  const material = new ShaderMaterial({ uniforms: { envMap: { value: pmremTarget.texture }, grid: { value: grid }, lod: { value: 0 } }, vertexShader: 'void main() { gl_Position = vec4(position.xy, 0.0, 1.0); }', fragmentShader: PMREM_SAMPLE_FRAG });
  const scene = new Scene();
  scene.add(new Mesh(new PlaneGeometry(2, 2), material));
  const camera = new OrthographicCamera();
  const sampleTarget = new WebGLRenderTarget(6 * grid, grid, { type: FloatType, depthBuffer: false });
  const pmremSamples = BENCH_ROUGHNESS.map((r) => {
    // three's materials read roughness r at LOD maxLod r (2 - r) (roughnessToMip).
    material.uniforms['lod']!.value = maxLod * r * (2 - r);
    renderer.setRenderTarget(sampleTarget);
    renderer.render(scene, camera);
    const out = new Float32Array(6 * grid * grid * 4);
    renderer.readRenderTargetPixels(sampleTarget, 0, 0, 6 * grid, grid, out);
    renderer.setRenderTarget(null);
    return out;
  });
  const pmremSize = pmremTarget.width;
  sampleTarget.dispose();
  material.dispose();
  pmremTarget.dispose();
  pmremGenerator.dispose();
  cube.dispose();
  renderer.dispose();
  renderer.forceContextLoss();
  return {
    size, sourceFaces, grid,
    ours: { ...ours, samples: oursSamples, outputSize, stagesMs: oursStagesMs },
    oursIbl,
    pmrem: { ...pmrem, samples: pmremSamples, outputSize: pmremSize },
  };
}
