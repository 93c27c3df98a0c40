#!/usr/bin/env node
// npm start: set up on first run, build what is stale, serve the app and print the URL.
//   npm start               http://localhost:5173 (this machine only)
//   npm start -- --host     HTTPS on every interface with a self-signed certificate,
//                           for opening on a phone (WebXR needs a secure context)
import { spawn } from 'node:child_process';
import path from 'node:path';
import { buildNative, buildWasm } from './build.mjs';
import { StepError, repoRoot } from './lib/common.mjs';
import { setup } from './setup.mjs';

const args = process.argv.slice(2);
const host = args.includes('--host');

try {
  await setup();
  await buildNative();
  await buildWasm();
} catch (e) {
  console.error(`\n[lumicap] start failed: ${e instanceof StepError ? e.message : e.stack}`);
  process.exit(1);
}

const viteArgs = ['--port', '5173'];
if (host) viteArgs.push('--host', '0.0.0.0');
console.log(`[lumicap] serving the app with Vite${host ? ' over HTTPS on all interfaces' : ''}; Ctrl-C stops it`);
const child = spawn(process.execPath, [path.join(repoRoot, 'node_modules', 'vite', 'bin', 'vite.js'), ...viteArgs], {
  cwd: repoRoot,
  stdio: 'inherit',
  env: { ...process.env, LUMICAP_HTTPS: host ? '1' : '0' },
});
for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => child.kill(sig));
child.on('exit', (code) => process.exit(code ?? 0));
