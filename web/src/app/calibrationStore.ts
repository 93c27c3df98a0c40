// Camera calibrations kept per device in IndexedDB, so a phone is calibrated once (the
// thesis stores its inverse response on the device, 3.3.1). Key: the device description
// and the camera (calibrationKey). Records are versioned: an older version is refused with a
// message (nothing is migrated yet: there is only version 1).
import type { ResponseModelData, ResponseTableData } from '../core/lumicap_core';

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

const DB_NAME = 'lumicap';
const STORE = 'calibrations';

export function calibrationKey(device: string, cameraLabel: string): string {
  return `${device} | ${cameraLabel || 'camera'}`;
}

function open(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    if (!globalThis.indexedDB) return reject(new Error('this browser has no IndexedDB to keep the calibration in'));
    const req = indexedDB.open(DB_NAME, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE, { keyPath: 'key' });
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error('IndexedDB could not be opened'));
  });
}

function run<T>(mode: IDBTransactionMode, body: (s: IDBObjectStore) => IDBRequest<T>): Promise<T> {
  return open().then(
    (db) =>
      new Promise<T>((resolve, reject) => {
        const tx = db.transaction(STORE, mode);
        const req = body(tx.objectStore(STORE));
        tx.oncomplete = () => (db.close(), resolve(req.result));
        tx.onerror = tx.onabort = () => (db.close(), reject(tx.error ?? req.error ?? new Error('IndexedDB transaction failed')));
      }),
  );
}

/** The stored calibration of this device and camera, null when there is none; throws on an unusable record. */
export async function loadCalibration(key: string): Promise<StoredCalibration | null> {
  const r = (await run<StoredCalibration | undefined>('readonly', (s) => s.get(key) as IDBRequest<StoredCalibration | undefined>)) ?? null;
  if (r && r.version !== CALIBRATION_RECORD_VERSION) throw new Error(`the stored calibration has record version ${r.version}, this app reads ${CALIBRATION_RECORD_VERSION}: calibrate again`);
  return r;
}

export async function saveCalibration(c: Omit<StoredCalibration, 'version'>): Promise<void> {
  await run('readwrite', (s) => s.put({ ...c, version: CALIBRATION_RECORD_VERSION }));
}
