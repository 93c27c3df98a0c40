import type { Browser, Page } from '@playwright/test';
export const CHROMIUM_EXECUTABLE: string;
export const CHROMIUM_ARGS: string[];
export function openApp(url: string, query?: string): Promise<{ browser: Browser; page: Page; errors: string[] }>;
