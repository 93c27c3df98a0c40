// Writes `npm run eval`'s output folder: eval.json (every figure), eval.md (tables,
// definitions, images), coverage.svg (coverage over time) and images/*.png.
import fs from 'node:fs';
import path from 'node:path';
import { METHODS } from '../../web/src/lab/evalMethods';
import type { DriftTraceTruth, MethodResult, OrientationAccuracy, SceneResult } from '../../web/src/lab/evalScene';

/** The phone engines' radiometry, per scene: one table row each. */
function radiometryRows(results: SceneResult[]): string[] {
  const rows: string[] = ['| scene | method | images | exposures median | exposures p90 | response R / G / B | response solved | calibration R / G / B |', '|---|---|---|---|---|---|---|---|'];
  for (const r of results) {
    for (const m of r.methods) {
      const a = m.radiometry;
      if (!a) continue;
      const pct = (x: number) => `${(100 * x).toFixed(1)}%`;
      const cal = r.calibration?.ok ? r.calibration.responseLogRmse.map((x) => f(x)).join(' / ') : r.calibration ? `failed: ${r.calibration.message}` : '-';
      rows.push(`| ${r.spec.id} | ${m.method} | ${a.images} | ${pct(a.exposureErrorMedian)} | ${pct(a.exposureErrorP90)} | ${a.responseLogRmse.map((x) => f(x)).join(' / ')} | ${a.responseSolved ? 'yes' : `no: held as calibrated${a.message ? ` (${a.message})` : ''}`} | ${m.method === 'hdr-lumicap-phone' ? cal : '-'} |`);
    }
  }
  return rows;
}
import type { MachineInfo } from './runEval';

export const METRIC_DEFINITIONS = `
- **coverage**: solid-angle fraction of the map's texels whose value comes mostly from
  captured data (alpha >= 0.5) rather than from a fill. With the thesis's flat fill
  (sdr-thesis, hdr-thesis, the /fill-ambient rows) that is the probe's own images; with
  lumicap's fills it is *effective coverage*: data of any probe of the session (its own
  images, its previous map, other probes' maps). Static and ambient maps hold no data
  (0); the oracle is all data (1).
- **radiance (covered)**: solid-angle-weighted RMSE of log radiance (natural log, mean
  over R, G, B) over covered texels, after the single global scale that minimises it
  (HDR from relative exposures is known up to scale). 0.1 is about 10% per texel.
- **radiance (sphere)**: the same over the whole sphere at the same scale, ambient fill
  included: comparable across all methods.
- **scale**: that global scale (fitted over covered texels; over the whole sphere for the
  static and ambient maps, which hold no data). All later metrics use the scaled map.
- **irradiance**: relative RMSE (RGB, sqrt(sum of squared errors / sum of squared truth))
  of SH9 irradiance over 1000 Fibonacci-sphere normals against the ground truth's SH9.
- **specular r0.25 / r0.5**: relative RMSE (solid-angle weighted, RGB) of the GGX-
  prefiltered light at roughness 0.25 / 0.5, read as shading reads it (between two stored
  levels: web/src/common/specularLod.ts) on faces of n/2 and n/4 texels, against the
  prefiltered ground truth read the same way.
- **spheres dB / lantern dB**: four spheres (smooth and rough metal, smooth and rough
  white dielectric) and the Khronos Lantern rendered under the method's lighting vs the
  ground truth's (same renderer, exposure putting the truth's mean at 18% grey, sRGB
  output): RMS error over object pixels, 20 log10(rms / 255). Lower is better; -40 dB is
  1% of full scale.
- **peak**: recovered radiance of the brightest 0.1% (by solid angle) of ground-truth
  texels, as a ratio to the truth (1 is exact; a clipped sun is far below 1).
- **first build / 80%**: session seconds until the first probe build finished, and until
  the core's coverage estimate of the probe nearest the object reached 80% (never: -).
- **exposures** (phone engines with exposures from the pixels): each image's estimated
  exposure relative to the first image of the last solve, against the true ratio:
  |estimated / true - 1|, median and 90th percentile over the solve's images.
- **response**: RMSE of log f^-1 over codes 16..240 against the synthetic camera's true
  curve, per channel (R / G / B).
`;

/** An image's file name: the fill rows' '/' becomes '.'. */
const imageFile = (sceneId: string, name: string) => `${sceneId}-${name.replace(/\//g, '.')}.png`;

const f = (x: number | null | undefined, digits = 3) => (x === null || x === undefined || !Number.isFinite(x) ? '-' : x.toFixed(digits));

function methodRow(m: MethodResult): string {
  return `| ${m.method} | ${f(m.coverage, 3)} | ${f(m.radianceLogRmse)} | ${f(m.radianceLogRmseSphere)} | ${m.scale.toPrecision(3)} | ${f(m.irradianceRelRmse)} | ${f(m.specularRelRmse.r025)} | ${f(m.specularRelRmse.r050)} | ${f(m.renderDb.spheres, 1)} | ${f(m.renderDb.lantern, 1)} | ${f(m.peakRatio)} |`;
}

const HEADER = '| method | coverage | radiance (covered) | radiance (sphere) | scale | irradiance | specular r0.25 | specular r0.5 | spheres dB | lantern dB | peak |\n|---|---|---|---|---|---|---|---|---|---|---|';

/** Captured methods scored on another probe than lumicap's (their engine built a different nearest one). */
function otherProbes(r: SceneResult): string {
  const other = r.methods.filter((m) => m.probe >= 0 && m.probe !== r.evaluatedProbe).map((m) => `${m.method} on probe ${m.probe}`);
  return other.length ? `; each method is scored on its own nearest built probe: ${other.join(', ')}` : '';
}

/** The mean view ceiling (SceneResult.viewCeiling) of the scenes a table is over: its coverage column's ceiling. */
function ceilingLine(results: SceneResult[]): string {
  const mean = results.reduce((a, r) => a + r.viewCeiling, 0) / Math.max(results.length, 1);
  return `View ceiling over these scenes: ${f(mean)} on the mean (the sphere's share inside any frame's image at its true orientation; no map holds more data than its session saw).`;
}

/** Mean of each metric per method over the scenes where the method produced a map (probe -1: a mean has none). */
/** The scenes the means are over: the drift stress scene is reported on its own (its 10 deg/min is not a typical tracker). */
const headline = (results: SceneResult[]) => results.filter((r) => r.spec.driftDegreesPerMinute === undefined);

export function summarise(results: SceneResult[]): MethodResult[] {
  const byMethod = new Map<string, MethodResult[]>();
  for (const r of results) for (const m of r.methods) byMethod.set(m.method, [...(byMethod.get(m.method) ?? []), m]);
  const mean = (v: Array<number | null>) => {
    const ok = v.filter((x): x is number => x !== null && Number.isFinite(x));
    return ok.length ? ok.reduce((a, b) => a + b, 0) / ok.length : Number.NaN;
  };
  return [...byMethod.entries()].sort(([a], [b]) => METHODS.indexOf(a as MethodResult['method']) - METHODS.indexOf(b as MethodResult['method'])).map(([method, ms]) => ({
    method: method as MethodResult['method'],
    probe: -1,
    coverage: mean(ms.map((m) => m.coverage)),
    radianceLogRmse: mean(ms.map((m) => m.radianceLogRmse)),
    radianceLogRmseSphere: mean(ms.map((m) => m.radianceLogRmseSphere)),
    scale: Math.exp(mean(ms.map((m) => Math.log(m.scale)))),
    irradianceRelRmse: mean(ms.map((m) => m.irradianceRelRmse)),
    specularRelRmse: { r025: mean(ms.map((m) => m.specularRelRmse.r025)), r050: mean(ms.map((m) => m.specularRelRmse.r050)) },
    renderDb: { spheres: mean(ms.map((m) => m.renderDb.spheres)), lantern: mean(ms.map((m) => m.renderDb.lantern)) },
    peakRatio: mean(ms.map((m) => m.peakRatio)),
  }));
}

/** The drift correction's table: per scene and HDR engine, the kept images' true orientation error, reported and as used, and the accepted registrations' own error. */
function orientationRows(results: SceneResult[]): string[] {
  const rows = ['| scene | method | images | reported median | reported p90 | used median | used p90 | used median: images registered / not (count) | registered | refused | registration error RMS |', '|---|---|---|---|---|---|---|---|---|---|---|'];
  for (const r of results) for (const m of r.methods) {
    const o = m.orientation;
    if (o && !m.method.includes('/')) rows.push(`| ${r.spec.id} | ${m.method} | ${o.images} | ${f(o.reportedMedian)} | ${f(o.reportedP90)} | ${f(o.usedMedian)} | ${f(o.usedP90)} | ${o.byImage ? splitByRegistration(o.byImage) : '-'} | ${o.registered} | ${o.refused} | ${o.trace ? f(registrationErrorRms(o.trace)) : '-'} |`);
  }
  return rows;
}

/** The used error's median over the kept images with a registration of their own and over the rest (OrientationAccuracy.byImage). */
function splitByRegistration(byImage: NonNullable<OrientationAccuracy['byImage']>): string {
  const median = (registered: number) => {
    const v = byImage.filter((b) => b[1] === registered).map((b) => Math.hypot(b[2], b[3], b[4])).sort((a, b) => a - b);
    return `${v.length > 0 ? f(v[Math.floor(v.length / 2)]!) : '-'} (${v.length})`;
  };
  return `${median(1)} / ${median(0)}`;
}

/** RMS over accepted registrations of their own yaw error under the mosaic model (degrees; DriftTraceTruth). */
function registrationErrorRms(trace: DriftTraceTruth): number {
  const errors = trace.registrations.flatMap((r) => (r[3] === 1 && r[5] !== null ? [r[5]] : []));
  return errors.length > 0 ? Math.sqrt(errors.reduce((s, e) => s + e * e, 0) / errors.length) : Number.NaN;
}

/** The figures that must repeat exactly with the same seeds (everything but wall time and images). */

/** Coverage against what the session saw: the view ceiling, the kept images' views, the map's coverage (lumicap's engines). */
function coverageRows(results: SceneResult[]): string[] {
  const rows = ['| scene | view ceiling (every frame) | method | kept images\' views | coverage |', '|---|---|---|---|---|'];
  for (const r of results) for (const m of r.methods) {
    if (m.keptViewCoverage !== undefined && (m.method === 'hdr-lumicap' || m.method === 'hdr-lumicap-phone')) rows.push(`| ${r.spec.id} | ${f(r.viewCeiling)} | ${m.method} | ${f(m.keptViewCoverage)} | ${f(m.coverage)} |`);
  }
  return rows;
}

export function reproducibleFigures(results: SceneResult[]): unknown {
  return results.map(({ images: _images, wallSeconds: _wall, ...rest }) => rest);
}

function coverageSvg(results: SceneResult[]): string {
  const w = 900;
  const h = 360;
  const left = 50;
  const bottom = 40;
  const tMax = Math.max(1, ...results.map((r) => r.settings.durationSeconds));
  const colours = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
  const x = (t: number) => left + (t / tMax) * (w - left - 310); // the legend takes the right 300 px
  const y = (c: number) => h - bottom - c * (h - bottom - 20);
  const lines = results.map((r, i) => {
    const pts = r.timeline.map(([t, c]) => `${x(t).toFixed(1)},${y(c).toFixed(1)}`).join(' ');
    return `<polyline fill="none" stroke="${colours[i % colours.length]}" stroke-width="1.5" points="${pts}"/>` +
      `<text x="${w - 295}" y="${30 + i * 16}" font-size="11" fill="${colours[i % colours.length]}">${r.spec.id}</text>`;
  });
  const ticks: string[] = [];
  for (let c = 0; c <= 1.0001; c += 0.2) ticks.push(`<line x1="${left}" x2="${x(tMax)}" y1="${y(c)}" y2="${y(c)}" stroke="#ddd"/><text x="${left - 6}" y="${y(c) + 4}" font-size="11" text-anchor="end">${c.toFixed(1)}</text>`);
  for (let t = 0; t <= tMax + 1e-9; t += tMax / 6) ticks.push(`<text x="${x(t)}" y="${h - bottom + 16}" font-size="11" text-anchor="middle">${t.toFixed(0)}</text>`);
  return `<svg xmlns="http://www.w3.org/2000/svg" width="${w}" height="${h}" font-family="sans-serif">
<rect width="100%" height="100%" fill="white"/>
${ticks.join('\n')}
<line x1="${left}" x2="${x(tMax)}" y1="${y(0.8)}" y2="${y(0.8)}" stroke="#999" stroke-dasharray="4 3"/>
${lines.join('\n')}
<text x="${(left + x(tMax)) / 2}" y="${h - 6}" font-size="12" text-anchor="middle">session seconds</text>
<text x="14" y="${(h - bottom) / 2}" font-size="12" transform="rotate(-90 14 ${(h - bottom) / 2})" text-anchor="middle">coverage of the probe nearest the object (core estimate)</text>
</svg>
`;
}

export function writeReport(outDir: string, results: SceneResult[], machine: MachineInfo, command: string): { json: string; markdown: string } {
  fs.mkdirSync(path.join(outDir, 'images'), { recursive: true });
  for (const r of results) {
    for (const [name, url] of Object.entries(r.images)) fs.writeFileSync(path.join(outDir, 'images', imageFile(r.spec.id, name)), Buffer.from(url.slice(url.indexOf(',') + 1), 'base64'));
  }
  const summary = summarise(headline(results));
  const json = path.join(outDir, 'eval.json');
  fs.writeFileSync(json, `${JSON.stringify({ command, machine, summary, scenes: results.map(({ images, ...rest }) => ({ ...rest, images: Object.keys(images).map((n) => `images/${imageFile(rest.spec.id, n)}`) })) }, null, 1)}\n`);
  fs.writeFileSync(path.join(outDir, 'coverage.svg'), coverageSvg(results));
  const s = results[0]?.settings;
  const md: string[] = [
    '# lumicap capture quality against ground truth',
    '',
    `Command: \`${command}\`. Machine: ${machine.cpu} (${machine.cores} cores), ${machine.os}, ${machine.browser}, WebGL on ${machine.glRenderer}, Node ${machine.node}.`,
    s ? `Sessions: synthetic, ${s.durationSeconds} s at ${s.fps} frames/s, ${s.width}x${s.height} JPEG, noise, 3 deg/min yaw drift (10 in the -drift10 scene) with 0.15 deg jitter and 5 mm position noise, a response curve per panorama (scene headings); cube face ${s.faceSize}.` : '',
    '',
    'Methods: **static** (the app\'s neutral fallback room), **ambient** (one colour: the ground truth\'s solid-angle mean), **oracle-16-srgb8** (the truth at 16 texels per face, exposed like the camera, clipped to [0, 1], sRGB8: the best map in WebXR\'s default reflection format), **sdr-thesis** (thesis 4.4), **hdr-thesis** (thesis 4.5 as written), **hdr-lumicap** (the thesis\'s HDR method with our corrections: per-channel weights, clipped values distrusted, border falloff in the weights, coverage gain; frames outside the capture radius kept as far-field images; the whole-sphere fill: previous map, other probes\' maps, pull-push over an up/down prior). The thesis engines use its strict capture radius and flat ambient fill. **/fill-** rows: the same engine\'s probe re-extracted from its kept images with each fill, without its previous map: **ambient** (the thesis\'s flat colour), **pull-push** (over the up/down prior fitted to the data), **shared** (other probes\' maps, then pull-push).',
    '',
    '## Phone camera: mean over the auto-exposure scenes',
    '',
    'The same frames through every engine: the **-phone** engines get pixels and poses only (no exposure time, no response), as a phone browser gives them; the others get the exposure times and the response (the metadata camera: an upper bound). **sdr-thesis-phone** and **hdr-t1-phone**: t = 1 and sRGB (what live capture did before); **hdr-lumicap-phone-srgb-prior**: exposures and response from the pixels, the response\'s exponent from the sRGB prior (no calibration); **hdr-lumicap-phone**: exposures from the pixels, the response from a device calibration (the thesis\'s method, once per device: seven exposures of a still view, AlignMTB and Debevec and Malik), held as calibrated (CaptureOptions.resolveCalibratedResponse re-solves it).',
    '',
    HEADER,
    ...summarise(headline(results).filter((r) => r.spec.exposure === 'auto')).map(methodRow),
    '',
    ceilingLine(headline(results).filter((r) => r.spec.exposure === 'auto')),
    '',
    '## Mean over all scenes',
    '',
    HEADER,
    ...summary.map(methodRow),
    '',
    ceilingLine(headline(results)),
    '',
    '## Exposures and response recovered from the pixels (phone engines)',
    '',
    ...radiometryRows(results),
    '',
    '## Coverage against what the session saw',
    '',
    "**View ceiling**: the sphere's share (directions 2.8 degrees apart) inside at least one frame's image at its true orientation: no map of the session can hold data of more. **Kept images' views**: the same over the images the engine holds at the end (images evicted by the memory budget earlier are not counted, though their data may live on in the map). **Coverage**: the evaluated probe's map, as in the tables above.",
    '',
    ...coverageRows(results),
    '',
    '## Orientation of the kept images (drift correction)',
    '',
    "Degrees between each kept image's orientation and the synthetic camera's truth, over the images each engine holds at the end: as the tracker reported it, and as the builds use it (lumicap's engines register each kept image to the probe's map in a worker and filter the drift, capture/driftCorrection.ts; **-drift-off** takes the tracker's poses; **-clean-poses** is fed the true poses). **Images registered / not**: the used error's median over the kept images whose own registration was accepted and over the rest (the drift at their time, plus, with the graph model, what the registrations aligned with them say of their own offset; per image in eval.json's orientation.byImage). **Registration error RMS**: the accepted registrations' measured yaw against what the truth says they should measure, the image's true offset plus the mean error of the build's images under its view as they were placed (capture/mosaicWeights.ts; per registration in eval.json's orientation.trace).",
    '',
    ...orientationRows(results),
    '',
    '## Metrics',
    METRIC_DEFINITIONS,
    '## Coverage over time',
    '',
    '![coverage over time](coverage.svg)',
    '',
  ];
  for (const r of results) {
    md.push(`## ${r.spec.id}`, '');
    md.push(`${r.spec.panorama} (${r.spec.kind}), ${r.spec.trajectory} trajectory, ${r.spec.exposure} exposure, ${r.spec.response} response, seed ${r.spec.seed}: ${r.frames} frames, ${r.keptImages} kept, ${r.probesCreated} probe(s) created, ${r.probesBuilt} built (${r.builds} builds); evaluated probe ${r.evaluatedProbe} (lumicap's nearest built probe to the object${otherProbes(r)}). First build at ${f(r.firstBuildSeconds, 1)} s, 80% coverage at ${f(r.coverage80Seconds, 1)} s. View ceiling ${f(r.viewCeiling)} (the sphere's share inside any frame's image at its true orientation: no map of this session can hold more data). Wall time ${r.wallSeconds.toFixed(0)} s.`, '');
    const cs = r.clippedSources;
    if (cs) md.push(`Clipped sources (lumicap, last build of the evaluated probe): ${cs.clippedTexels} texels clipped in every image, ${cs.regions} region(s), ${cs.modelled} modelled; main source ${cs.mainDirectionErrorDegrees === null ? 'none modelled' : `${cs.mainDirectionErrorDegrees.toFixed(2)} deg from the truth's brightest texel`}${cs.notes.length ? `; ${cs.notes.join('; ')}` : ''}.`, '');
    md.push(HEADER, ...r.methods.map(methodRow), '');
    const names = Object.keys(r.images);
    if (names.length) {
      md.push('| | map | spheres | lantern |', '|---|---|---|---|');
      for (const m of ['truth', ...r.methods.map((x) => x.method)]) {
        const img = (kind: string) => (names.includes(`${m}-${kind}`) ? `![${m} ${kind}](images/${imageFile(r.spec.id, `${m}-${kind}`)})` : '');
        md.push(`| ${m} | ${img('map')} | ${img('spheres')} | ${img('lantern')} |`);
      }
      md.push('');
    }
  }
  const markdown = path.join(outDir, 'eval.md');
  fs.writeFileSync(markdown, `${md.join('\n')}\n`);
  return { json, markdown };
}

/** The console table: one line per scene and method. */
export function printTable(results: SceneResult[], log: (s: string) => void = console.log): void {
  const pad = (s: string, n: number) => s.padEnd(n);
  log(`${pad('scene', 44)}${pad("method", 30)}${['cover', 'rad', 'radSph', 'irr', 'spec.25', 'spec.5', 'sphDb', 'lanDb', 'peak'].map((x) => x.padStart(8)).join('')}`);
  const rows = (id: string, ms: MethodResult[]) => {
    for (const m of ms) log(`${pad(id, 44)}${pad(m.method, 30)}${[f(m.coverage), f(m.radianceLogRmse), f(m.radianceLogRmseSphere), f(m.irradianceRelRmse), f(m.specularRelRmse.r025), f(m.specularRelRmse.r050), f(m.renderDb.spheres, 1), f(m.renderDb.lantern, 1), f(m.peakRatio)].map((x) => x.padStart(8)).join('')}`);
  };
  for (const r of results) rows(r.spec.id, r.methods);
  rows('MEAN', summarise(headline(results)));
  rows('MEAN auto (phone)', summarise(headline(results).filter((r) => r.spec.exposure === 'auto')));
  for (const r of results) log(`${pad(r.spec.id, 44)}first build ${f(r.firstBuildSeconds, 1)} s, 80% coverage ${f(r.coverage80Seconds, 1)} s, view ceiling ${f(r.viewCeiling)}, ${r.keptImages} kept, ${r.probesBuilt}/${r.probesCreated} probes built; clipped ${r.clippedSources ? `${r.clippedSources.clippedTexels} texels, ${r.clippedSources.regions} regions, ${r.clippedSources.modelled} modelled, main ${f(r.clippedSources.mainDirectionErrorDegrees)} deg [${r.clippedSources.notes.join('; ')}]` : '-'}`);
  for (const r of results) {
    for (const m of r.methods) {
      const a = m.radiometry;
      if (a) log(`${pad(r.spec.id, 44)}${pad(m.method, 30)} exposures median ${(100 * a.exposureErrorMedian).toFixed(1)}% p90 ${(100 * a.exposureErrorP90).toFixed(1)}% over ${a.images}; response log RMSE ${a.responseLogRmse.map((x) => f(x)).join('/')}${a.responseSolved ? '' : ` (response held as calibrated${a.message ? `; ${a.message}` : ''})`}`);
    }
    for (const m of r.methods) {
      const o = m.orientation;
      if (o && !m.method.includes('/')) log(`${pad(r.spec.id, 44)}${pad(m.method, 30)} orientation error of ${o.images} kept images: reported median ${f(o.reportedMedian)} p90 ${f(o.reportedP90)} deg, used median ${f(o.usedMedian)} p90 ${f(o.usedP90)} deg; ${o.registered} registered, ${o.refused} refused${o.lastRefusal ? ` (last: ${o.lastRefusal})` : ''}`);
    }
    if (r.calibration) log(`${pad(r.spec.id, 44)}bracket calibration ${r.calibration.ok ? `log RMSE ${r.calibration.responseLogRmse.map((x) => f(x)).join('/')}` : `failed: ${r.calibration.message}`}`);
  }
}
