import type { Browser, Page } from '@playwright/test';
export const CHROMIUM_EXECUTABLE: string;
export const CHROMIUM_ARGS: string[];
export function openLab(url: string): Promise<{ browser: Browser; page: Page; errors: string[] }>;
