import { defineConfig } from '@playwright/test';

// Headless Debian Chromium on SwiftShader (no GPU here): never a Playwright browser download.
import { CHROMIUM_ARGS, CHROMIUM_EXECUTABLE } from './tools/lib/chromium.mjs';

export default defineConfig({
  testDir: 'e2e',
  timeout: 120000,
  fullyParallel: false,
  workers: 1,
  retries: 0,
  reporter: [['list'], ['json', { outputFile: 'build/test-results/e2e.json' }]],
  outputDir: 'build/test-results/e2e-artifacts',
  use: {
    baseURL: 'http://127.0.0.1:4173',
    headless: true,
    launchOptions: { executablePath: CHROMIUM_EXECUTABLE, args: CHROMIUM_ARGS },
  },
  webServer: {
    // Serves the production build (npm test builds it first).
    command: 'node node_modules/vite/bin/vite.js preview --host 127.0.0.1 --port 4173 --strictPort',
    url: 'http://127.0.0.1:4173',
    reuseExistingServer: false,
    timeout: 60000,
  },
});
