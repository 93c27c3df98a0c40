// What lumicap keeps on this device, in one IndexedDB database ('lumicap'), one object
// store per kind of record:
//   calibrations  the camera's response per device (calibrationStore.ts), so a phone is
//                 calibrated once;
//   settings      the user's choices in the page (settingsStore.ts);
//   captures      a replayed session's probes, kept across a reload (captureStore.ts).
// Every record carries its own format version: a reader migrates older records it knows
// and refuses others with a message. Writes are single transactions, so a failed write
// (a full quota) leaves the previous record as it was. forgetEverything() deletes it all.
export const DB_NAME = 'lumicap';
/** Database version 1 had calibrations only; 2 added settings and captures. */
export const DB_VERSION = 2;
export type StoreName = 'calibrations' | 'settings' | 'captures';
const STORES: readonly StoreName[] = ['calibrations', 'settings', 'captures'];

function open(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    if (!globalThis.indexedDB) return reject(new Error('this browser has no IndexedDB to keep data in'));
    const req = indexedDB.open(DB_NAME, DB_VERSION);
    req.onupgradeneeded = () => {
      for (const name of STORES) if (!req.result.objectStoreNames.contains(name)) req.result.createObjectStore(name, { keyPath: 'key' });
    };
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error('IndexedDB could not be opened'));
    req.onblocked = () => reject(new Error('the stored data is held open by another lumicap tab; close it and try again'));
  });
}

/** A quota error, in any browser's wording. */
export function isQuotaError(e: unknown): boolean {
  const name = (e as { name?: string } | null)?.name ?? '';
  return name === 'QuotaExceededError' || name === 'NS_ERROR_DOM_QUOTA_REACHED' || /quota/i.test(String((e as Error)?.message ?? ''));
}

/** One request in one transaction; resolves when the transaction has committed. */
export function inStore<T>(store: StoreName, mode: IDBTransactionMode, body: (s: IDBObjectStore) => IDBRequest<T>): Promise<T> {
  return open().then(
    (db) =>
      new Promise<T>((resolve, reject) => {
        const told = (e: unknown) => (isQuotaError(e) ? Object.assign(new Error(`this device's storage for the page is full (${(e as Error).message})`), { name: 'QuotaExceededError' }) : e);
        const tx = db.transaction(store, mode);
        let req: IDBRequest<T>;
        try {
          req = body(tx.objectStore(store));
        } catch (e) {
          // A request refused at once (a clone or quota error): nothing was written.
          tx.abort();
          db.close();
          reject(told(e));
          return;
        }
        tx.oncomplete = () => (db.close(), resolve(req.result));
        tx.onerror = tx.onabort = () => {
          db.close();
          reject(told(tx.error ?? req.error ?? new Error('IndexedDB transaction failed')));
        };
      }),
  );
}

export const getRecord = <T>(store: StoreName, key: string) => inStore<T | undefined>(store, 'readonly', (s) => s.get(key) as IDBRequest<T | undefined>);
export const putRecord = <R extends { key: string }>(store: StoreName, record: R) => inStore(store, 'readwrite', (s) => s.put(record));
export const deleteRecord = (store: StoreName, key: string) => inStore(store, 'readwrite', (s) => s.delete(key));

/** Deletes every record lumicap keeps on this device (the whole database). */
export function forgetEverything(): Promise<void> {
  return new Promise((resolve, reject) => {
    if (!globalThis.indexedDB) return resolve();
    const req = indexedDB.deleteDatabase(DB_NAME);
    req.onsuccess = () => resolve();
    req.onerror = () => reject(req.error ?? new Error('the stored data could not be deleted'));
    req.onblocked = () => reject(new Error('the stored data is held open by another lumicap tab; close it and try again'));
  });
}
