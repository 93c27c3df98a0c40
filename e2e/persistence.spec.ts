// What lumicap keeps on the device (app/localStore.ts): a replayed session's probes across
// a reload (the object lit at once, the maps bit for bit), the page's settings, records of
// another version refused with a message, a failed write (a full quota) told and nothing
// corrupted, and "Forget everything stored" deleting it all. (The camera calibration kept
// per device and used after a reload without calibrating again: live-ar.spec.ts, which
// seeds a database of version 1, as the earlier app wrote it, and so also covers the
// upgrade to version 2.)
import { type Page, expect, test } from '@playwright/test';
import type { LumicapPageApi } from '../web/src/app/automation';
import { halfToFloat } from '../web/src/common/half';
import { decodeFaces } from './helpers/cubeReadback';

declare global {
  interface Window {
    lumicap?: LumicapPageApi;
    __failPuts?: boolean;
  }
}

test.describe.configure({ timeout: 240000 });

const DEMO = '/?session=data/sessions/demo.zip&speed=max&loop=0&model=none';

async function playedToEnd(page: Page): Promise<void> {
  await page.waitForFunction(() => document.body.dataset.playback === 'ended' || !!document.body.dataset.error, null, { timeout: 200000 });
  expect(await page.evaluate(() => document.body.dataset.error ?? null)).toBeNull();
}

const storageInfo = (page: Page) => page.locator('#storage-info');

/** The kept capture records, read straight from IndexedDB (not through the app): each map's halves as base64. */
async function keptRecords(page: Page): Promise<Array<{ version: number; savedAt: string; maps: Record<number, string> }>> {
  return page.evaluate(
    () =>
      new Promise((resolve, reject) => {
        const req = indexedDB.open('lumicap');
        req.onerror = () => reject(req.error);
        req.onsuccess = () => {
          const db = req.result;
          if (!db.objectStoreNames.contains('captures')) return (db.close(), resolve([]));
          const all = db.transaction('captures').objectStore('captures').getAll();
          all.onsuccess = () => {
            db.close();
            resolve(
              all.result.map((r: { version: number; savedAt: string; maps: Array<{ probe: number; halves: Uint16Array }> }) => {
                const maps: Record<number, string> = {};
                for (const m of r.maps) {
                  const b = new Uint8Array(m.halves.buffer, m.halves.byteOffset, m.halves.byteLength);
                  let s = '';
                  for (let k = 0; k < b.length; k += 0x8000) s += String.fromCharCode(...b.subarray(k, k + 0x8000));
                  maps[m.probe] = btoa(s);
                }
                return { version: r.version, savedAt: r.savedAt, maps };
              }),
            );
          };
          all.onerror = () => reject(all.error);
        };
      }),
  );
}

/** The kept records in brief: version, probes kept, when. */
const keptCaptures = async (page: Page) => (await keptRecords(page)).map((r) => ({ version: r.version, maps: Object.keys(r.maps).length, savedAt: r.savedAt }));

test("a replayed session's probes come back after a reload, bit for bit, without capturing again", async ({ page }) => {
  await page.goto(DEMO);
  await playedToEnd(page);
  // The end of playback keeps the last builds at once; wait for the write of the last CPU copy.
  await page.waitForFunction(() => {
    const c = window.lumicap!.state().capture!;
    return c.building === null && c.pendingCopies === 0 && c.keptCopies === c.cpuCopies;
  }, null, { timeout: 30000, polling: 250 });
  const before = await page.evaluate(() => ({ lit: window.lumicap!.state().capture!.litProbes }));
  expect(before.lit.length).toBeGreaterThan(0);
  await expect(storageInfo(page)).toContainText(`${before.lit.length} probes kept on this device for the next visit`);
  const kept = (await keptRecords(page))[0]!.maps;
  expect(Object.keys(kept).map(Number).sort()).toEqual([...before.lit].sort());
  await page.goto(DEMO.replace('speed=max', 'autoplay=0'));
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await expect(storageInfo(page)).toContainText(`${before.lit.length} probes kept from the visit of`);
  const after = await page.evaluate(() => {
    const s = window.lumicap!.state();
    return { lit: s.capture!.litProbes, builds: s.capture!.builds.length, maps: s.capture!.litProbes.map((p) => window.lumicap!.probeMap(p)) };
  });
  expect([...after.lit].sort()).toEqual([...before.lit].sort());
  expect(after.builds).toBe(0); // nothing was built again: the maps are the kept ones
  // Each restored map (read back from the GPU) equals the kept record's halves, texel for texel.
  for (const p of before.lit) {
    const gpu = decodeFaces(after.maps[after.lit.indexOf(p)]!);
    const halves = new Uint16Array(Buffer.from(kept[p]!, 'base64').buffer.slice(0));
    const n = gpu[0]!.length;
    let differ = 0;
    gpu.forEach((face, f) => face.forEach((v, k) => (v !== halfToFloat(halves[f * n + k]!) ? differ++ : 0)));
    expect(differ, `probe ${p}: texels differing from the kept record`).toBe(0);
  }
  // Playing on shows the frames already captured without capturing them twice.
  await page.evaluate(() => window.lumicap!.player.play());
  await playedToEnd(page);
  expect(await page.evaluate(() => window.lumicap!.state().capture!.builds.length)).toBe(0);
  // ?keep=0: nothing is restored.
  await page.goto(`${DEMO.replace('speed=max', 'autoplay=0')}&keep=0`);
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  expect(await page.evaluate(() => window.lumicap!.state().capture!.litProbes)).toEqual([]);
});

test('a full storage is told and leaves the kept probes as they were; Forget everything deletes them', async ({ page }) => {
  // Fault injection: once asked, writes of captures fail as a full quota does.
  await page.addInitScript(() => {
    const put = IDBObjectStore.prototype.put;
    IDBObjectStore.prototype.put = function (this: IDBObjectStore, ...args: Parameters<typeof put>) {
      if (window.__failPuts && this.name === 'captures') throw new DOMException('injected: the quota is used up', 'QuotaExceededError');
      return put.apply(this, args);
    };
  });
  await page.goto(DEMO.replace('speed=max', 'speed=1'));
  await expect(storageInfo(page)).toContainText('kept on this device for the next visit', { timeout: 200000 });
  const first = await keptCaptures(page);
  expect(first).toHaveLength(1);
  await page.evaluate(() => {
    window.__failPuts = true;
    window.lumicap!.player.pause();
  });
  await page.evaluate(() => window.lumicap!.open('?session=data/sessions/demo.zip', { speed: 'max' }));
  await playedToEnd(page);
  await expect(storageInfo(page)).toContainText('could not be kept for the next visit', { timeout: 30000 });
  await expect(storageInfo(page)).toContainText('storage for the page is full');
  expect(await keptCaptures(page)).toEqual(first); // the earlier record, untouched and readable
  await page.click('#forget-stored');
  await expect(storageInfo(page)).toContainText('is deleted');
  expect(await keptCaptures(page)).toEqual([]);
});

test('settings are kept; records of another version are refused with a message', async ({ page }) => {
  await page.goto('/?autoplay=0&model=none');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.selectOption('#lighting-mode', 'static');
  await page.selectOption('#export-format', 'ktx2');
  await page.waitForTimeout(500);
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await expect(page.locator('#lighting-mode')).toHaveValue('static');
  await expect(page.locator('#export-format')).toHaveValue('ktx2');
  // A settings record of a future version: the defaults, and the reason.
  await page.evaluate(
    () =>
      new Promise<void>((resolve, reject) => {
        const req = indexedDB.open('lumicap');
        req.onsuccess = () => {
          const tx = req.result.transaction('settings', 'readwrite');
          tx.objectStore('settings').put({ key: 'page', version: 99, settings: { lightingMode: 'static' } });
          tx.oncomplete = () => (req.result.close(), resolve());
          tx.onerror = () => reject(tx.error);
        };
      }),
  );
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await expect(storageInfo(page)).toContainText('the kept settings have record version 99, this app reads 1: the defaults apply');
  await expect(page.locator('#lighting-mode')).toHaveValue('captured');
});

test('kept probes of another record version are refused with a message and dropped', async ({ page }) => {
  await page.goto(DEMO);
  await playedToEnd(page);
  await expect(storageInfo(page)).toContainText('kept on this device for the next visit', { timeout: 30000 });
  await page.evaluate(
    () =>
      new Promise<void>((resolve, reject) => {
        const req = indexedDB.open('lumicap');
        req.onsuccess = () => {
          const store = req.result.transaction('captures', 'readwrite').objectStore('captures');
          const all = store.getAll();
          all.onsuccess = () => {
            for (const r of all.result) store.put({ ...r, version: 0 });
            store.transaction.oncomplete = () => (req.result.close(), resolve());
          };
          all.onerror = () => reject(all.error);
        };
      }),
  );
  await page.goto(DEMO.replace('speed=max', 'autoplay=0'));
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await expect(storageInfo(page)).toContainText('kept probes not used: the probes kept from an earlier visit have record version 0, this app reads 1; they were dropped');
  expect(await page.evaluate(() => window.lumicap!.state().capture!.litProbes)).toEqual([]);
  expect(await keptCaptures(page)).toEqual([]);
});
