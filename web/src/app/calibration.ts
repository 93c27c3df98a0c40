// Which response prior a capture without the camera's response starts from: a bracket
// calibrated with Debevec and Malik (the thesis's method, 3.3.1) from the session's own
// bracket or the phone's stored calibration, else sRGB. A failed calibration says why and
// leaves the previous prior (or sRGB) in place: capture goes on either way.
import type { LumicapCoreModule, ResponseModelData, ResponseTableData } from '../core/lumicap_core';
import type { CalibrationBracket } from '../sources/frame';

export type CalibrationOrigin = 'session bracket' | 'device' | 'none';

export interface CalibrationState {
  origin: CalibrationOrigin;
  /** The self-calibration's prior (null: sRGB). */
  model: ResponseModelData | null;
  /** What happened, for the page (a failure's reason, or the fit). */
  message: string;
}

export const NO_CALIBRATION: CalibrationState = { origin: 'none', model: null, message: 'no calibration: the response prior is sRGB' };

/** A bracket through the core (AlignMTB, CalibrateDebevec); on failure the fallback stays, with the reason. */
export function calibrateBracket(core: LumicapCoreModule, bracket: CalibrationBracket, origin: CalibrationOrigin, fallback: CalibrationState = NO_CALIBRATION): { state: CalibrationState; inverse: ResponseTableData | null } {
  const r = core.calibrateFromBracket(bracket.images, bracket.width, bracket.height, 4, bracket.seconds);
  if (!r.ok) return { state: { ...fallback, message: `the calibration bracket was not used: ${r.message}; ${fallback.origin === 'none' ? 'the response prior stays sRGB' : `the ${fallback.origin} calibration stays`}` }, inverse: null };
  const rms = r.fitRmsLog.map((x) => x.toFixed(3)).join('/');
  return { state: { origin, model: r.model, message: `response calibrated from the ${origin} (${bracket.images.length} exposures, Debevec and Malik; model fit ${rms} log RMSE per channel)` }, inverse: r.inverse };
}
