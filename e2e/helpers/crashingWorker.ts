// Before the page loads: the next Worker whose URL contains `urlPart`, once the page sets
// window.__crashNextWorker, is swapped for one that throws as it starts (a crashed worker).
import type { Page } from '@playwright/test';

export async function installCrashingWorker(page: Page, urlPart: string): Promise<void> {
  await page.addInitScript((part) => {
    const Original = window.Worker;
    const w = window as unknown as { __crashNextWorker: boolean };
    w.__crashNextWorker = false;
    window.Worker = class extends Original {
      constructor(url: string | URL, options?: WorkerOptions) {
        const crash = w.__crashNextWorker && String(url).includes(part);
        if (crash) w.__crashNextWorker = false;
        super(crash ? URL.createObjectURL(new Blob(['throw new Error("simulated crash")'], { type: 'text/javascript' })) : url, options);
      }
    } as typeof Worker;
  }, urlPart);
}
