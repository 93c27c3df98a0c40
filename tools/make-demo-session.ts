// Makes the bundled demo session at set-up: a synthetic session rendered on the CPU
// (the reference renderer) from a fetched Poly Haven panorama, JPEG-encoded with
// jpeg-js, written with the app's own SessionWriter.
// Usage: tsx tools/make-demo-session.ts <panorama.hdr> <out.zip>
import { createHash } from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import jpeg from 'jpeg-js';
import { renderFrameCpu } from '../web/src/sources/synthetic/cpuRenderer';
import { decodeHdr } from '../web/src/common/panorama';
import { DEFAULT_SYNTHETIC, type SyntheticConfig, intrinsicsOf, planSession } from '../web/src/sources/synthetic/plan';
import { syntheticFrame, syntheticHeader } from '../web/src/sources/synthetic/syntheticSession';
import { proceduralTrajectory } from '../web/src/sources/synthetic/trajectory';
import { MemorySink, SessionWriter } from '../web/src/sources/sessionWriter';

export const DEMO_CONFIG: SyntheticConfig = {
  ...DEFAULT_SYNTHETIC,
  panoramaName: 'st_fagans_interior_1k.hdr',
  seed: 2026,
  durationSeconds: 12,
  exposure: 'bracketed',
  encoding: 'jpeg',
  jpegQuality: 0.9,
};

async function main(): Promise<void> {
  const [hdrPath, outPath] = process.argv.slice(2);
  if (!hdrPath || !outPath) throw new Error('usage: make-demo-session.ts <panorama.hdr> <out.zip>');
  const hdrBytes = new Uint8Array(fs.readFileSync(hdrPath));
  const pano = decodeHdr(hdrBytes);
  const config = { ...DEMO_CONFIG, panoramaName: path.basename(hdrPath) };
  const plan = planSession(config, proceduralTrajectory(config.seed, config.durationSeconds), pano);
  const sink = new MemorySink();
  const sha = createHash('sha256').update(hdrBytes).digest('hex');
  const writer = new SessionWriter(syntheticHeader(config, sha, 'lumicap make-demo-session (CPU reference renderer)'), sink);
  const options = { intrinsics: intrinsicsOf(config), response: config.response, radianceScale: config.radianceScale, noise: config.noise, seed: config.seed };
  const t0 = Date.now();
  for (const planned of plan) {
    const frame = await syntheticFrame(config, planned, (f) => renderFrameCpu(pano, f, options), async (rgba, width, height) => ({
      bytes: new Uint8Array(jpeg.encode({ data: rgba, width, height }, Math.round(config.jpegQuality * 100)).data),
      mimeType: 'image/jpeg',
    }));
    writer.addFrame(frame);
  }
  writer.finish();
  fs.mkdirSync(path.dirname(outPath), { recursive: true });
  fs.writeFileSync(`${outPath}.tmp`, sink.bytes());
  fs.renameSync(`${outPath}.tmp`, outPath);
  console.log(`demo session: ${plan.length} frames in ${((Date.now() - t0) / 1000).toFixed(1)} s, ${(fs.statSync(outPath).size / 1e6).toFixed(2)} MB -> ${outPath}`);
}

main().catch((e: unknown) => {
  console.error(`make-demo-session failed: ${(e as Error).message}`);
  process.exit(1);
});
