// The model-viewer example (web/examples/model-viewer.html): lumicap captures a replayed
// session; each time the probe nearest the object gets new lighting, its Radiance .hdr
// export becomes <model-viewer>'s environment-image (a blob URL), exposure included.
import '@google/model-viewer';
import { Lumicap } from '../lib/index';

const params = new URLSearchParams(location.search);
const status = document.getElementById('status')!;
const viewer = document.getElementById('viewer') as HTMLElement & { environmentImage: string | null; exposure: number };
let shownUrl: string | null = null;

try {
  const lumicap = await Lumicap.create();
  lumicap.on('lighting', async ({ probe }) => {
    if (probe !== lumicap.nearestLitProbe(0, 0)) return;
    const hdr = await lumicap.exportProbe(probe, 'hdr');
    const url = URL.createObjectURL(new Blob([hdr as BlobPart], { type: 'image/vnd.radiance' }));
    // model-viewer tells an HDR by the URL's ending or a hash; a blob URL has neither.
    viewer.environmentImage = `${url}#.hdr`;
    // The camera's exposure: radiance x exposure is the frame's linear pixel.
    viewer.exposure = lumicap.pipeline?.capture.frameExposureSeconds ?? 1;
    if (shownUrl) setTimeout((old: string) => URL.revokeObjectURL(old), 5000, shownUrl);
    shownUrl = url;
    document.body.dataset.environment = String(probe);
    status.textContent = `Probe ${probe} lights the Lantern (${hdr.length} bytes of .hdr).`;
  });
  status.textContent = 'Capturing the session…';
  const source = await lumicap.openSession(params.get('session') ?? '../data/sessions/demo.zip');
  lumicap.play(source, { speed: 'max' });
  await lumicap.finished();
  lumicap.finishPendingWork(); // the last build's IBL (no frames come after the end to run it)
  await new Promise((r) => setTimeout(r, 0)); // the adapter's update after that lighting
  document.body.dataset.ready = 'true';
} catch (e) {
  status.textContent = `Could not light the model: ${(e as Error).message}`;
  document.body.dataset.error = (e as Error).message;
}
