// Makes the bundled demo session at set-up: a synthetic session rendered on the CPU
// (the reference renderer) from a fetched Poly Haven panorama, JPEG-encoded with
// jpeg-js, written with the app's own SessionWriter. The camera is an AR user's
// (trajectory.ts arUserTrajectory): 40 s walking around the object placed 1 m ahead of
// the first frame and looking at it, glancing up and around now and then, so the placed
// object is in view most of the time. The app loops it (main.ts).
// Usage: tsx tools/make-demo-session.ts <panorama.hdr> <out.zip>
import { createHash } from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import jpeg from 'jpeg-js';
import { renderFrameCpu } from '../web/src/sources/synthetic/cpuRenderer';
import { decodeHdr } from '../web/src/common/panorama';
import { DEFAULT_SYNTHETIC, type SyntheticConfig, intrinsicsOf, planSession } from '../web/src/sources/synthetic/plan';
import { syntheticFrame, syntheticHeader } from '../web/src/sources/synthetic/syntheticSession';
import { arUserTrajectory } from '../web/src/sources/synthetic/trajectory';
import { MemorySink, SessionWriter } from '../web/src/sources/sessionWriter';

export const DEMO_CONFIG: SyntheticConfig = {
  ...DEFAULT_SYNTHETIC,
  panoramaName: 'st_fagans_interior_1k.hdr',
  seed: 2034,
  durationSeconds: 40,
  // 480x360: the CPU renderer takes about 100 s for the 400 frames at set-up (640x480: about 3 minutes).
  width: 480,
  height: 360,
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
  const plan = planSession(config, arUserTrajectory(config.seed, config.durationSeconds), pano);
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
