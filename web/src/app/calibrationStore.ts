// Camera calibrations kept per device (localStore.ts), so a phone is calibrated once (the
// thesis stores its inverse response on the device, 3.3.1). Key: the device description
// and the camera (calibrationKey). Records are versioned: an older version is refused with a
// message (nothing is migrated yet: there is only version 1).
import type { ResponseModelData, ResponseTableData } from '../core/lumicap_core';
import { getRecord, putRecord } from './localStore';

export const CALIBRATION_RECORD_VERSION = 1;

export interface StoredCalibration {
  version: number;
  key: string;
  /** The response model (the self-calibration's prior) and Debevec's table it was fitted to. */
  model: ResponseModelData;
  inverse: ResponseTableData;
  createdAt: string;
  /** The bracket's exposure times, seconds. */
  seconds: number[];
}

export function calibrationKey(device: string, cameraLabel: string): string {
  return `${device} | ${cameraLabel || 'camera'}`;
}

/** The stored calibration of this device and camera, null when there is none; throws on an unusable record. */
export async function loadCalibration(key: string): Promise<StoredCalibration | null> {
  const r = (await getRecord<StoredCalibration>('calibrations', key)) ?? null;
  if (r && r.version !== CALIBRATION_RECORD_VERSION) throw new Error(`the stored calibration has record version ${r.version}, this app reads ${CALIBRATION_RECORD_VERSION}: calibrate again`);
  return r;
}

export async function saveCalibration(c: Omit<StoredCalibration, 'version'>): Promise<void> {
  await putRecord('calibrations', { ...c, version: CALIBRATION_RECORD_VERSION });
}
