// The page side of live AR: the Enter AR button, the DOM overlay (capture progress, a
// map of the probe grid with the user and the object, lighting, place, record, exit),
// and the messages when AR cannot run. The session logic is in live/liveArSession.ts.
import type { AppController } from '../appController';
import { probeExposureControl } from '../live/exposureCapability';
import { LiveArSession, type LiveStatus } from '../live/liveArSession';
import { opfsRecordingFile } from '../live/liveRecorder';
import { detectImmersiveAr } from '../live/xrSupport';

const byId = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

function drawMap(canvas: HTMLCanvasElement, s: LiveStatus, spacing: number): void {
  const ctx = canvas.getContext('2d');
  if (!ctx) return;
  const w = canvas.width;
  const scale = w / (6 * spacing); // 6 cells across, centred on the user
  const [ux, uz] = s.user;
  const toPx = (x: number, z: number): [number, number] => [w / 2 + (x - ux) * scale, w / 2 + (z - uz) * scale];
  ctx.clearRect(0, 0, w, w);
  for (const p of s.probes) {
    const [x, y] = toPx(p.x, p.z);
    ctx.fillStyle = p.built ? 'rgba(80, 200, 120, 0.8)' : 'rgba(255, 255, 255, 0.35)';
    ctx.fillRect(x - (spacing * scale) / 2 + 1, y - (spacing * scale) / 2 + 1, spacing * scale - 2, spacing * scale - 2);
  }
  if (s.object) {
    const [x, y] = toPx(s.object[0], s.object[1]);
    ctx.fillStyle = '#ffcc33';
    ctx.beginPath();
    ctx.arc(x, y, 5, 0, 2 * Math.PI);
    ctx.fill();
  }
  ctx.fillStyle = '#4aa3ff';
  ctx.beginPath();
  ctx.arc(w / 2, w / 2, 4, 0, 2 * Math.PI);
  ctx.fill();
}

const recordingName = () => `lumicap-live-${new Date().toISOString().replace(/[:.]/g, '-')}.zip`;

export function setUpLiveAr(app: AppController, afterSession: () => void): void {
  const button = byId<HTMLButtonElement>('enter-ar');
  const message = byId('ar-message');
  const overlay = byId('ar-overlay');
  const overlayMessage = byId('ar-overlay-message');
  const record = byId<HTMLButtonElement>('ar-record');
  const download = byId<HTMLAnchorElement>('ar-download');
  const say = (el: HTMLElement, text: string) => {
    el.textContent = text;
    el.hidden = text === '';
  };
  let live: LiveArSession | null = null;
  void detectImmersiveAr().then((s) => {
    if (!s.ok) say(message, `${s.reason} The replay and synthetic demo work here.`);
  });
  button.addEventListener('click', async () => {
    if (live) return;
    const support = await detectImmersiveAr();
    if (!support.ok) {
      say(message, `${support.reason} The replay and synthetic demo work here.`);
      document.body.dataset.ar = 'unavailable';
      return;
    }
    button.disabled = true;
    say(message, 'starting AR…');
    try {
      const exposure = await probeExposureControl();
      // Recording from the start keeps every frame the core keeps (a replay then rebuilds the same maps).
      const recordTo = byId<HTMLInputElement>('ar-record-start').checked ? await opfsRecordingFile(recordingName()) : null;
      if (recordTo) record.textContent = 'Stop recording';
      live = await LiveArSession.start(
        app,
        overlay,
        {
          status(s) {
            say(byId('ar-progress'), `${(app.captureOptions.mode ?? 'hdr').toUpperCase()} capture · probe ${s.probe < 0 ? '-' : s.probe}: ${s.readyCones}/54 cones ready · ${s.builtProbes} built · ${s.kept} kept of ${s.cameraFrames} camera frames${s.placed ? '' : s.hit ? ' · tap or Place to put the object' : ' · looking for a surface…'}`);
            say(byId('ar-lighting'), `lighting: ${s.lighting}${s.recording ? ` · recording ${s.recording.frames} frames, ${(s.recording.writtenBytes / 1e6).toFixed(1)} MB` : ''}`);
            drawMap(byId<HTMLCanvasElement>('ar-map'), s, app.capture?.scheduler.config.spacingMetres ?? 1);
            document.body.dataset.arFrames = String(s.frames);
          },
          message: (text) => say(overlayMessage, text),
          ended(reason) {
            overlay.hidden = true;
            record.textContent = 'Record';
            live = null;
            button.disabled = false;
            document.body.dataset.ar = 'ended';
            say(message, `${reason}.`);
            afterSession();
          },
        },
        exposure,
        recordTo,
      );
      overlay.hidden = false;
      say(message, '');
      document.body.dataset.ar = 'running';
    } catch (e) {
      button.disabled = false;
      document.body.dataset.ar = 'failed';
      say(message, `${(e as Error).message} The replay and synthetic demo keep working.`);
    }
  });
  byId('ar-place').addEventListener('click', () => live?.requestPlace());
  byId('ar-exit').addEventListener('click', () => void live?.end());
  record.addEventListener('click', async () => {
    if (!live) return;
    try {
      if (!live.recording) {
        live.startRecording(await opfsRecordingFile(recordingName()), `live AR: ${navigator.userAgent}`);
        record.textContent = 'Stop recording';
        download.hidden = true;
      } else {
        record.disabled = true;
        const blob = await live.stopRecording();
        record.textContent = 'Record';
        if (blob) {
          if (download.href) URL.revokeObjectURL(download.href);
          download.href = URL.createObjectURL(blob);
          download.hidden = false;
        }
      }
    } catch (e) {
      say(overlayMessage, (e as Error).message);
    } finally {
      record.disabled = false;
    }
  });
  window.lumicap!.live = () => live;
}
