// Which response prior a capture without the camera's response starts from: a bracket
// calibrated with Debevec and Malik (the thesis's method, 3.3.1) from the session's own
// bracket or the phone's stored calibration, else sRGB. A failed calibration says why and
// leaves sRGB in place: capture goes on either way.
import type { BracketCalibrationData, LumicapCoreModule, ResponseModelData, ResponseTableData } from '../core/lumicap_core';
import type { CalibrationBracket } from '../sources/frame';
import { CoreWorker } from '../core/coreWorker';

export type CalibrationOrigin = 'session bracket' | 'device' | 'none';

export interface CalibrationState {
  origin: CalibrationOrigin;
  /** The self-calibration's prior (null: sRGB). */
  model: ResponseModelData | null;
  /** What happened, for the page (a failure's reason, or the fit). */
  message: string;
}

export const NO_CALIBRATION: CalibrationState = { origin: 'none', model: null, message: 'no calibration: the response prior is sRGB' };

/** A bracket (RGBA8) through the core: AlignMTB, then Debevec's solve with the paper's weights. */
export function calibrateBracketCurve(core: LumicapCoreModule, bracket: CalibrationBracket): BracketCalibrationData {
  return core.calibrateFromBracket(bracket.images, bracket.width, bracket.height, 4, bracket.seconds, 'paper');
}

/** What the page keeps of a calibration: its state (the prior, or why sRGB stays) and the table to store. */
function calibrationFrom(r: BracketCalibrationData, bracket: CalibrationBracket, origin: CalibrationOrigin, note = ''): { state: CalibrationState; inverse: ResponseTableData | null } {
  if (!r.ok) return { state: { ...NO_CALIBRATION, message: `the calibration bracket was not used: ${r.message}; the response prior stays sRGB${note}` }, inverse: null };
  const rms = r.fitRmsLog.map((x) => x.toFixed(3)).join('/');
  return { state: { origin, model: r.model, message: `response calibrated from the ${origin} (${bracket.images.length} exposures, Debevec and Malik; model fit ${rms} log RMSE per channel)${note}` }, inverse: r.inverse };
}

/**
 * A bracket through a core worker of its own (AlignMTB and Debevec off the main thread,
 * issue #16; the worker is made for it and ended after). If the worker fails, the main
 * thread calibrates instead, and the message says so.
 */
export async function calibrateBracketInWorker(core: LumicapCoreModule, bracket: CalibrationBracket, origin: CalibrationOrigin, makeWorker: () => CoreWorker = () => new CoreWorker()): Promise<{ state: CalibrationState; inverse: ResponseTableData | null }> {
  const worker = makeWorker();
  try {
    return calibrationFrom(await worker.calibrateBracket({ images: bracket.images, width: bracket.width, height: bracket.height, seconds: bracket.seconds }), bracket, origin);
  } catch (e) {
    return calibrationFrom(calibrateBracketCurve(core, bracket), bracket, origin, ` (on the main thread: ${(e as Error).message})`);
  } finally {
    worker.dispose();
  }
}
