// The hole fill (capture/holeFill.ts) on the GPU against what is known: a smooth field
// with holes (pull-push over the up/down prior vs the flat ambient colour, continuity
// across face edges), the prior against a float64 least-squares solve of the same
// data, other probes' maps never overriding a probe's own data, and a probe whose
// images were evicted rebuilding and growing (the thesis's flat fill stays frozen).
import { expect, test } from '@playwright/test';
import { cubeFaceDirection, directionToTexel, faceSolidAngles, texelDirection } from '../web/src/common/cubeMath';
import { decodeFaces } from './helpers/cubeReadback';
import { openLab } from './helpers/lab';

const N = 32;
type Field = 'smooth' | 'constant-a' | 'constant-b' | 'platform-scaled';
// The platform's estimate as SH9 radiance: L(d) = A + B d.y per channel, and the same
// field as the capture sees it: x S per channel (exposure scale and white balance).
const SH_A = [1.0, 0.8, 0.6];
const SH_B = [0.5, 0.3, 0.1];
const CAPTURE_SCALE = [3, 2, 0.5];
const PLATFORM_SH = Array.from({ length: 27 }, (_, i) => (i < 3 ? SH_A[i]! / 0.282094791773878 : i < 6 ? SH_B[i - 3]! / 0.48860251190292 : 0));
const field = (kind: Field, d: readonly number[]): [number, number, number] => {
  if (kind === 'platform-scaled') return [0, 1, 2].map((c) => CAPTURE_SCALE[c]! * (SH_A[c]! + SH_B[c]! * d[1]!)) as [number, number, number];
  if (kind === 'constant-a') return [2, 1, 0.5];
  if (kind === 'constant-b') return [0.25, 0.5, 4];
  const v = 1 + 0.5 * d[1]! + 0.3 * d[0]!; // brighter up, a left-right gradient the prior cannot know
  return [v, 0.8 * v, 0.6 * v + 0.1];
};
// Holes: a cap above 58 degrees elevation (7.5% of the sphere) and a 25-degree cone on
// the +X/+Z face edge.
const EDGE = [Math.SQRT1_2, 0, Math.SQRT1_2];
const inHole = (d: readonly number[]) => d[1]! > 0.85 || d[0]! * EDGE[0]! + d[2]! * EDGE[2]! > Math.cos((25 * Math.PI) / 180);

/** Extraction inputs for a field seen everywhere except the holes (weights 1: radiance = RGB). */
function accumulationOf(kind: Field, holes: (d: readonly number[]) => boolean) {
  const acc: number[][] = [];
  const fall: number[][] = [];
  for (let f = 0; f < 6; f++) {
    const a = new Array<number>(N * N * 4).fill(0);
    const w = new Array<number>(N * N * 4).fill(0);
    for (let j = 0; j < N; j++) for (let i = 0; i < N; i++) {
      const d = texelDirection(f, i, j, N);
      if (holes(d)) continue;
      const k = (j * N + i) * 4;
      a.splice(k, 4, ...field(kind, d), 1);
      w.splice(k, 4, 1, 1, 1, 1);
    }
    acc.push(a);
    fall.push(w);
  }
  return { acc, fall };
}

/** platformSh: the platform's SH as the prior; platformCube: the window key of a PlatformLightEstimate whose cube is the prior. */
async function extract(page: import('@playwright/test').Page, runs: Array<{ acc: number[][]; fall: number[][]; fill: string; neighbour?: { acc: number[][]; fall: number[][] }; platformSh?: number[]; platformCube?: string }>) {
  return page.evaluate(({ runs, n }) => {
    const { gl, gpu, blocks: lab } = window.lumicapLab!;
    const faceArray = (faces: number[][]) => {
      const t = lab.createFaceArray(gl, n, gl.RGBA32F, 'test input');
      gl.bindTexture(gl.TEXTURE_2D_ARRAY, t.texture);
      faces.forEach((f, layer) => gl.texSubImage3D(gl.TEXTURE_2D_ARRAY, 0, 0, 0, layer, n, n, 1, gl.RGBA, gl.FLOAT, new Float32Array(f)));
      gl.bindTexture(gl.TEXTURE_2D_ARRAY, null);
      return t;
    };
    const extractor = new lab.RadianceExtractor(gpu);
    const out = runs.map((r) => {
      const inputs = (x: { acc: number[][]; fall: number[][] }) => ({ mode: 'hdr' as const, accumulation: faceArray(x.acc), falloff: faceArray(x.fall), perChannel: true, coverageGain: 4 });
      const neighbours = [];
      if (r.neighbour) {
        const map = lab.createCubeTarget(gl, n, gl.RGBA16F, 'neighbour', Math.log2(n) + 1);
        extractor.run(inputs(r.neighbour), map, 'ambient');
        neighbours.push({ map, weight: 0.25 });
      }
      const output = lab.createCubeTarget(gl, n, gl.RGBA16F, 'output', Math.log2(n) + 1);
      const cube = r.platformCube ? (window as unknown as Record<string, InstanceType<typeof lab.PlatformLightEstimate>>)[r.platformCube]!.prior('reflection') : null;
      const platform = r.platformSh ? { kind: 'sh' as const, sh: new Float32Array(r.platformSh) } : cube;
      extractor.run(inputs(r), output, r.fill as 'ambient', { previous: null, neighbours, platform });
      const faces = lab.readFaces(gl, output).map(lab.floatsToBase64);
      return { faces, prior: r.fill === 'ambient' ? null : extractor.lastPrior(), priorKind: platform?.kind ?? null };
    });
    extractor.dispose();
    return out;
  }, { runs, n: N });
}

test('pull-push over the up/down prior fills holes in a smooth field, continuous across face edges, better than the flat colour', async ({ page }) => {
  await openLab(page);
  const input = accumulationOf('smooth', inHole);
  const [flat, pushed] = await extract(page, [{ ...input, fill: 'ambient' }, { ...input, fill: 'pull-push' }]);
  const errors = (faces: Float32Array[]) => {
    const out: number[] = [];
    for (let f = 0; f < 6; f++) for (let j = 0; j < N; j++) for (let i = 0; i < N; i++) {
      const d = texelDirection(f, i, j, N);
      if (!inHole(d)) continue;
      const k = (j * N + i) * 4;
      const truth = field('smooth', d);
      for (let c = 0; c < 3; c++) out.push(Math.abs(faces[f]![k + c]! / truth[c]! - 1));
    }
    return out.sort((a, b) => a - b);
  };
  const mean = (x: number[]) => x.reduce((a, b) => a + b, 0) / x.length;
  const flatErr = errors(decodeFaces(flat!.faces));
  const faces = decodeFaces(pushed!.faces);
  const pushErr = errors(faces);
  // Measured (SwiftShader): pull-push mean 0.9%, max 3.6%; the flat colour 26.5% mean.
  // The field varies by 0.3 x left-right, which the prior does not model, so the fill
  // interpolates it from the hole's rim; 2% mean and 8% max leave room for other GPUs'
  // half-float rounding and filtering, and a fill that ignored the rim would miss both.
  expect(mean(pushErr), 'pull-push mean relative error in the holes').toBeLessThan(0.02);
  expect(pushErr[pushErr.length - 1]!, 'pull-push max relative error in the holes').toBeLessThan(0.08);
  expect(mean(pushErr), 'pull-push beats the flat colour').toBeLessThan(0.3 * mean(flatErr));
  // Continuity: in the holes, the step to a neighbouring texel across a face edge is no
  // larger than the largest step inside a face (a fill made face by face would jump).
  let within = 0;
  let across = 0;
  for (let f = 0; f < 6; f++) for (let j = 0; j < N; j++) for (let i = 0; i < N; i++) {
    if (!inHole(texelDirection(f, i, j, N))) continue;
    const here = faces[f]![(j * N + i) * 4 + 1]!;
    for (const [di, dj] of [[1, 0], [-1, 0], [0, 1], [0, -1]] as const) {
      // One texel further on the face plane (beyond its edge: on the next face).
      const o = directionToTexel(cubeFaceDirection(f, (2 * (i + di) + 1) / N - 1, (2 * (j + dj) + 1) / N - 1), N);
      if (!inHole(texelDirection(o.face, o.i, o.j, N))) continue;
      const step = Math.abs(faces[o.face]![(o.j * N + o.i) * 4 + 1]! - here);
      if (o.face === f) within = Math.max(within, step);
      else across = Math.max(across, step);
    }
  }
  expect(within, 'steps inside faces were measured').toBeGreaterThan(0);
  expect(across, 'steps across face edges were measured').toBeGreaterThan(0);
  expect(across, 'largest step across a face edge vs inside a face').toBeLessThanOrEqual(1.5 * within);
});

test('the up/down prior equals a float64 ridge least-squares fit of the same data', async ({ page }) => {
  await openLab(page);
  const below = (d: readonly number[]) => d[1]! > 0.5; // data below 30 degrees elevation only
  const [run] = await extract(page, [{ ...accumulationOf('smooth', below), fill: 'pull-push' }]);
  // The same fit on the CPU: weights = texel solid angle, ridge 0.05 x sum w on beta.
  const omega = faceSolidAngles(N);
  let W = 0, Y = 0, YY = 0;
  const Z = [0, 0, 0], YZ = [0, 0, 0];
  for (let f = 0; f < 6; f++) for (let j = 0; j < N; j++) for (let i = 0; i < N; i++) {
    const d = texelDirection(f, i, j, N);
    if (below(d)) continue;
    const w = omega[j * N + i]!;
    const L = field('smooth', d);
    W += w; Y += w * d[1]!; YY += w * d[1]! ** 2;
    for (let c = 0; c < 3; c++) (Z[c]! += w * L[c]!), (YZ[c]! += w * d[1]! * L[c]!);
  }
  const det = W * (YY + 0.05 * W) - Y * Y;
  for (let c = 0; c < 3; c++) {
    let beta = (W * YZ[c]! - Y * Z[c]!) / det;
    const a0 = (Z[c]! - Y * beta) / W;
    beta = Math.max(-0.8 * a0, Math.min(0.8 * a0, beta));
    const alpha = (Z[c]! - Y * beta) / W;
    // float32 sums over 6 x 32 x 32 texels: 1e-4 relative.
    expect(Math.abs(run!.prior!.alpha[c]! / alpha - 1), `alpha ${c}`).toBeLessThan(1e-4);
    expect(Math.abs(run!.prior!.beta[c]! - beta) / alpha, `beta ${c}`).toBeLessThan(1e-4);
    expect(beta, 'brighter up: a positive gradient').toBeGreaterThan(0.1);
  }
});

test("another probe's map fills only what a probe lacks and never overrides its own data", async ({ page }) => {
  await openLab(page);
  const own = accumulationOf('constant-a', inHole);
  const neighbour = accumulationOf('constant-b', () => false); // seen everywhere
  const [run] = await extract(page, [{ ...own, fill: 'shared', neighbour }]);
  const faces = decodeFaces(run!.faces);
  let ownTexels = 0;
  let holeTexels = 0;
  for (let f = 0; f < 6; f++) for (let j = 0; j < N; j++) for (let i = 0; i < N; i++) {
    const d = texelDirection(f, i, j, N);
    const k = (j * N + i) * 4;
    const expected = field(inHole(d) ? 'constant-b' : 'constant-a', d);
    // Half-float output: 2^-11 relative.
    for (let c = 0; c < 3; c++) expect(Math.abs(faces[f]![k + c]! / expected[c]! - 1), `face ${f} texel ${i},${j} channel ${c}`).toBeLessThan(1e-3);
    expect(faces[f]![k + 3], 'data coverage: own or the neighbour').toBe(1);
    if (inHole(d)) holeTexels++;
    else ownTexels++;
  }
  expect(ownTexels).toBeGreaterThan(5000);
  expect(holeTexels).toBeGreaterThan(300);
});

test('a probe whose images were evicted rebuilds when revisited and keeps growing; the thesis fill keeps it frozen', async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(() => {
    const { gl, gpu, core, blocks: lab } = window.lumicapLab!;
    const w = 64;
    const h = 48;
    const run = (fill: string) => {
      const ibl = new lab.IblProcessor(gpu);
      const pipeline = new lab.ProbePipeline(gpu, core, ibl, null, { faceSize: 32, fill: fill as 'ambient', memoryBudgetBytes: Number.MAX_SAFE_INTEGER, scheduler: { minIntervalSeconds: 0, firstBuildReadyCones: 1, rebuildNewReadyCones: 1 } });
      const engine = pipeline.capture;
      let index = 0;
      // Three exposures of one view (fills one cone): yaw in radians about +Y, grey level.
      const look = (x: number, yaw: number, grey: number) => {
        const pixels = new Uint8Array(w * h * 4).fill(grey);
        for (const t of [1 / 100, 1 / 50, 1 / 25]) {
          engine.onFrame(
            { index, timestampSeconds: index * 0.1, worldFromCamera: { position: [x, 1.5, 0], orientation: [0, Math.sin(yaw / 2), 0, Math.cos(yaw / 2)] }, intrinsics: { fx: 40, fy: 40, cx: 32, cy: 24, width: w, height: h }, exposure: { seconds: t, iso: 100, source: 'metadata' }, image: { width: w, height: h, pixels } },
            { canSetExposure: false, knowsResponse: false },
          );
          index++;
        }
        engine.finishPendingWork();
      };
      const covered = () => {
        const faces = lab.readFaces(gl, engine.probeMaps(0)!.radiance!);
        let n = 0;
        for (const f of faces) for (let k = 3; k < f.length; k += 4) n += f[k]! >= 0.5 ? 1 : 0;
        return { n, front: Array.from(faces[5]!.slice((16 * 32 + 16) * 4, (16 * 32 + 16) * 4 + 4)), back: Array.from(faces[4]!.slice((16 * 32 + 16) * 4, (16 * 32 + 16) * 4 + 4)) };
      };
      look(0, 0, 100); // probe 0 looking down -Z
      const first = covered();
      const buildsBefore = engine.probeMaps(0)!.builds;
      // Room for three probes' maps and one probe's images.
      engine.options.memoryBudgetBytes = 3 * engine.memoryBytes().maps + 3 * w * h * 4 + 1024;
      look(2, 0, 100); // probe 1: probe 0 (least recently used) loses its images, keeps its map
      look(4, 0, 100); // probe 2
      const imagesAfterEviction = engine.imageBytes(0);
      engine.options.memoryBudgetBytes = Number.MAX_SAFE_INTEGER;
      look(0, Math.PI, 200); // back at probe 0, looking down +Z, a brighter wall
      const second = covered();
      const result = { first, second, builds: engine.probeMaps(0)!.builds - buildsBefore, imagesAfterEviction };
      pipeline.dispose();
      ibl.dispose();
      return result;
    };
    return { ours: run('pull-push'), thesis: run('ambient') };
  });
  expect(r.ours.imagesAfterEviction, 'probe 0 lost its images').toBe(0);
  expect(r.thesis.imagesAfterEviction).toBe(0);
  expect(r.ours.builds, 'ours: a rebuild after the revisit').toBeGreaterThanOrEqual(1);
  expect(r.ours.second.n, 'ours: coverage grows').toBeGreaterThan(1.5 * r.ours.first.n);
  // The first view (-Z, face 5 centre) is still data, at its first value; the new view (+Z) is brighter.
  expect(r.ours.second.front[3]).toBe(1);
  expect(Math.abs(r.ours.second.front[1]! / r.ours.first.front[1]! - 1)).toBeLessThan(2e-3);
  expect(r.ours.second.back[1]!).toBeGreaterThan(2 * r.ours.second.front[1]!);
  expect(r.thesis.builds, 'thesis: the rebuild is refused, the map frozen').toBe(0);
  expect(r.thesis.second.n).toBe(r.thesis.first.n);
});

test("the platform's estimate fills the holes at the capture's scale", async ({ page }) => {
  await openLab(page);
  const [run] = await extract(page, [{ ...accumulationOf('platform-scaled', inHole), fill: 'pull-push', platformSh: PLATFORM_SH }]);
  // The fitted scale per channel is the capture's (float32 sums: 1e-4).
  for (let c = 0; c < 3; c++) expect(Math.abs(run!.prior!.alpha[c]! / CAPTURE_SCALE[c]! - 1), `scale ${c}`).toBeLessThan(1e-4);
  const faces = decodeFaces(run!.faces);
  let holes = 0;
  for (let f = 0; f < 6; f++) for (let j = 0; j < N; j++) for (let i = 0; i < N; i++) {
    const d = texelDirection(f, i, j, N);
    if (!inHole(d)) continue;
    holes++;
    const expected = field('platform-scaled', d);
    // The holes are the scaled estimate itself (ratio 1 everywhere); half-float output: 2e-3.
    for (let c = 0; c < 3; c++) expect(Math.abs(faces[f]![(j * N + i) * 4 + c]! / expected[c]! - 1), `face ${f} texel ${i},${j} channel ${c}`).toBeLessThan(2e-3);
  }
  expect(holes).toBeGreaterThan(300);
});

// The platform's reflection cube map (WebXR getReflectionCubeMap) as the prior: a 16-px
// source cube in the light probe's space, P(d) = 0.3 + 0.2 d.y + 0.15 d.x (within sRGB8's
// range), copied into the capture's space rotated by 30 degrees about y, as 'srgba8'
// (SRGB8_ALPHA8, decoded by the sampler) and 'rgba16f'. Its own filter asks for mips it
// does not have, as a platform's texture may: the copy's sampler object must override it.
const probeField = (d: readonly number[]) => 0.3 + 0.2 * d[1]! + 0.15 * d[0]!;
const YAW = (30 * Math.PI) / 180;
// probe from capture, column-major: a rotation about y.
const PROBE_FROM_CAPTURE = [Math.cos(YAW), 0, -Math.sin(YAW), 0, 1, 0, Math.sin(YAW), 0, Math.cos(YAW)];
const toProbe = (d: readonly number[]) => [0, 1, 2].map((r) => PROBE_FROM_CAPTURE[r]! * d[0]! + PROBE_FROM_CAPTURE[3 + r]! * d[1]! + PROBE_FROM_CAPTURE[6 + r]! * d[2]!);

test("the platform's reflection cube map is copied into the capture's space (sRGB8 and RGBA16F) and fills the holes at the capture's scale", async ({ page }) => {
  await openLab(page);
  const copies = await page.evaluate(({ rotation }) => {
    const { gl, gpu, blocks: lab } = window.lumicapLab!;
    const field = (d: readonly number[]) => 0.3 + 0.2 * d[1]! + 0.15 * d[0]!;
    const srgb = (v: number) => Math.round(255 * (v <= 0.0031308 ? 12.92 * v : 1.055 * v ** (1 / 2.4) - 0.055));
    const out: Record<string, string[]> = {};
    for (const format of ['srgba8', 'rgba16f'] as const) {
      const src = gl.createTexture()!;
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, src);
      // Mutable storage, one level: with a mipmap filter it is incomplete unless the copy's sampler object overrides it.
      for (let f = 0; f < 6; f++) {
        const v = Array.from({ length: 256 }, (_, t) => field(lab.texelDirection(f, t % 16, Math.floor(t / 16), 16)));
        if (format === 'srgba8') gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, gl.SRGB8_ALPHA8, 16, 16, 0, gl.RGBA, gl.UNSIGNED_BYTE, Uint8Array.from(v.flatMap((x) => [srgb(x), srgb(x), srgb(x), 255])));
        else gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, gl.RGBA16F, 16, 16, 0, gl.RGBA, gl.FLOAT, Float32Array.from(v.flatMap((x) => [x, x, x, 1])));
      }
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
      const estimate = new lab.PlatformLightEstimate(gpu);
      estimate.setReflection(src, new Float32Array(rotation));
      out[format] = lab.readFaces(gl, estimate.reflectionCube!).map(lab.floatsToBase64);
      (window as unknown as Record<string, unknown>)[`platform-${format}`] = estimate; // kept for the fill below
      gl.deleteTexture(src);
    }
    return out;
  }, { rotation: PROBE_FROM_CAPTURE });
  const M = N; // the copy's face size (PLATFORM_CUBE_FACE_PX, 32) is the other tests' N: extract() below runs at N
  const errors = (faces: Float32Array[], rotate: boolean) => {
    let worst = 0;
    let sum = 0;
    for (let f = 0; f < 6; f++) for (let j = 0; j < M; j++) for (let i = 0; i < M; i++) {
      const d = texelDirection(f, i, j, M);
      const e = Math.abs(faces[f]![(j * M + i) * 4]! / probeField(rotate ? toProbe(d) : d) - 1);
      worst = Math.max(worst, e);
      sum += e;
    }
    return { worst, mean: sum / (6 * M * M) };
  };
  const srgbCopy = decodeFaces(copies.srgba8!);
  const halfCopy = decodeFaces(copies.rgba16f!);
  // Against the field itself at each copy texel's direction. Measured (SwiftShader): RGBA16F
  // mean 0.13%, worst 1.9% two texels from a face edge (bilinear reads of a 16-px cube: the
  // field's gradient over part of a source texel, 5.6 degrees); sRGB8 mean 0.31%, worst
  // 2.3% (8-bit codes add up to 0.4%). Limits 0.5% / 3% and 1% / 4%; ignoring the
  // 30-degree rotation errs 59% worst.
  const srgbErr = errors(srgbCopy, true);
  const halfErr = errors(halfCopy, true);
  expect(halfErr.mean, 'RGBA16F copy, mean relative error').toBeLessThan(0.005);
  expect(halfErr.worst, 'RGBA16F copy, worst relative error').toBeLessThan(0.03);
  expect(srgbErr.mean, 'sRGB8 copy, mean relative error').toBeLessThan(0.01);
  expect(srgbErr.worst, 'sRGB8 copy, worst relative error').toBeLessThan(0.04);
  expect(errors(halfCopy, false).worst, 'a copy that ignored the rotation would be caught').toBeGreaterThan(0.1);

  // The fill: data = S x the copy on the seen texels (face 32, the copy's size: the prior is
  // read at its texel centres), holes as in the tests above.
  const acc: number[][] = [];
  const fall: number[][] = [];
  for (let f = 0; f < 6; f++) {
    const a = new Array<number>(M * M * 4).fill(0);
    const w = new Array<number>(M * M * 4).fill(0);
    for (let j = 0; j < M; j++) for (let i = 0; i < M; i++) {
      if (inHole(texelDirection(f, i, j, M))) continue;
      const k = (j * M + i) * 4;
      a.splice(k, 4, ...[0, 1, 2].map((c) => CAPTURE_SCALE[c]! * halfCopy[f]![k + c]!), 1);
      w.splice(k, 4, 1, 1, 1, 1);
    }
    acc.push(a);
    fall.push(w);
  }
  const [run] = await extract(page, [{ acc, fall, fill: 'pull-push', platformCube: 'platform-rgba16f' }]);
  expect(run!.priorKind).toBe('cube');
  // The fitted scale per channel is the capture's (float32 sums: 1e-4).
  for (let c = 0; c < 3; c++) expect(Math.abs(run!.prior!.alpha[c]! / CAPTURE_SCALE[c]! - 1), `scale ${c}`).toBeLessThan(1e-4);
  const faces = decodeFaces(run!.faces);
  let holes = 0;
  for (let f = 0; f < 6; f++) for (let j = 0; j < M; j++) for (let i = 0; i < M; i++) {
    if (!inHole(texelDirection(f, i, j, M))) continue;
    holes++;
    const k = (j * M + i) * 4;
    // The holes are the scaled cube itself (ratio 1 everywhere); half-float output: 2e-3.
    for (let c = 0; c < 3; c++) expect(Math.abs(faces[f]![k + c]! / (CAPTURE_SCALE[c]! * halfCopy[f]![k + c]!) - 1), `face ${f} texel ${i},${j} channel ${c}`).toBeLessThan(2e-3);
  }
  expect(holes).toBeGreaterThan(300);
  // After a lost context the copy is gone with it: the SH is the prior until the platform's next cube.
  const afterLoss = await page.evaluate(() => {
    const { gpu, blocks: lab } = window.lumicapLab!;
    const estimate = (window as unknown as Record<string, InstanceType<typeof lab.PlatformLightEstimate>>)['platform-rgba16f']!;
    estimate.setSh(Array.from({ length: 27 }, (_, i) => (i < 3 ? 1 : 0)));
    const before = estimate.prior('reflection')?.kind;
    estimate.restoreGpu(gpu);
    return { before, after: estimate.prior('reflection')?.kind, cube: estimate.reflectionCube };
  });
  expect(afterLoss).toEqual({ before: 'cube', after: 'sh', cube: null });
});
