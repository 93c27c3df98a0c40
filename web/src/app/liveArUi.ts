// The page side of live AR: the Enter AR button, the DOM overlay (ui/liveArOverlay.ts:
// capture progress, a map of the probe grid with the user and the object, lighting;
// place, record, exit), and the messages when AR cannot run. The session logic is in
// liveArSession.ts.
import { probeExposureControl } from '../sources/live/exposureCapability';
import { opfsRecordingFile } from '../sources/live/liveRecorder';
import { detectImmersiveAr } from '../sources/live/xrSupport';
import { captureCameraBracket } from '../sources/live/cameraBracket';
import { drawProbeMap, lightingText, progressText } from '../ui/liveArOverlay';
import type { AppController } from './appController';
import { type CalibrationState, NO_CALIBRATION } from './calibration';
import { calibrationKey, loadCalibration, saveCalibration } from './calibrationStore';
import { LiveArSession } from './liveArSession';

const byId = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

const recordingName = () => `lumicap-live-${new Date().toISOString().replace(/[:.]/g, '-')}.zip`;

/** This device's stored calibration, or none (with the reason when the stored one is unusable). */
async function storedCalibration(): Promise<CalibrationState> {
  try {
    const c = await loadCalibration(DEVICE_KEY());
    return c ? { origin: 'device', model: c.model, message: `response prior: this phone's calibration of ${c.createdAt.slice(0, 10)} (${c.seconds.length} exposures)` } : NO_CALIBRATION;
  } catch (e) {
    return { ...NO_CALIBRATION, message: `the stored calibration was not used: ${(e as Error).message}` };
  }
}

/**
 * The phone's calibration key: its user agent and the environment camera (the one AR
 * uses; its label is not known before the camera is opened, and AR opens it itself).
 */
const DEVICE_KEY = () => calibrationKey(navigator.userAgent, 'environment camera');

/** Wires the AR controls; returns the running session, if any, for the automation API. */
export function setUpLiveAr(app: AppController, afterSession: () => void): () => LiveArSession | null {
  const calibrationInfo = byId('calibration-info');
  /** Takes a bracket, calibrates it and stores the result; on failure says why (the prior stays). */
  const calibrateCamera = async (): Promise<CalibrationState> => {
    const taken = await captureCameraBracket();
    if ('error' in taken) return { ...NO_CALIBRATION, message: `camera not calibrated: ${taken.error}; the response prior is sRGB` };
    const { state, inverse } = await app.calibrateBracket(taken.bracket, 'device');
    if (state.model && inverse) {
      try {
        await saveCalibration({ key: DEVICE_KEY(), model: state.model, inverse, createdAt: new Date().toISOString(), seconds: taken.bracket.seconds });
      } catch (e) {
        return { ...state, message: `${state.message}; not stored: ${(e as Error).message}` };
      }
    }
    return state;
  };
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
  const showDownload = (blob: Blob) => {
    if (download.href) URL.revokeObjectURL(download.href);
    download.href = URL.createObjectURL(blob);
    download.hidden = false;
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
      // The phone's calibration: stored from an earlier session, or taken now (seven
      // exposures of a still view, about three seconds) where the camera offers manual exposure.
      let calibration = await storedCalibration();
      if (calibration.origin === 'none' && exposure.status === 'manual-available') {
        say(message, 'calibrating the camera (hold still for three seconds)…');
        calibration = await calibrateCamera();
      }
      say(calibrationInfo, calibration.message);
      // Recording from the start keeps every frame the core keeps (a replay then rebuilds the same maps).
      const recordTo = byId<HTMLInputElement>('ar-record-start').checked ? await opfsRecordingFile(recordingName()) : null;
      if (recordTo) record.textContent = 'Stop recording';
      live = await LiveArSession.start(
        app,
        overlay,
        {
          status(s) {
            say(byId('ar-progress'), progressText(s, (app.settings.capture.mode ?? 'hdr').toUpperCase()));
            say(byId('ar-lighting'), lightingText(s));
            drawProbeMap(byId<HTMLCanvasElement>('ar-map'), s);
            document.body.dataset.arFrames = String(s.frames);
          },
          message: (text) => say(overlayMessage, text),
          recordingStopped(blob, reason) {
            record.textContent = 'Record';
            if (blob) showDownload(blob);
            say(overlayMessage, reason);
          },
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
        calibration,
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
  byId('calibrate-camera').addEventListener('click', async () => {
    const b = byId<HTMLButtonElement>('calibrate-camera');
    b.disabled = true;
    say(calibrationInfo, 'calibrating the camera (hold still for three seconds)…');
    say(calibrationInfo, (await calibrateCamera()).message);
    b.disabled = false;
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
        if (blob) showDownload(blob);
      }
    } catch (e) {
      say(overlayMessage, (e as Error).message);
    } finally {
      record.disabled = false;
    }
  });
  return () => live;
}
