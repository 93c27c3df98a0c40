// Shared helpers for the set-up, build and test scripts: paths, progress lines,
// child processes with live progress, and stamps that make every step idempotent.
import { spawn, spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const repoRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');

// Everything fetched or built from outside the repo lives here, so a fresh clone
// (CI) on the same machine reuses it. Override with LUMICAP_CACHE.
export const cacheRoot = process.env.LUMICAP_CACHE || path.join(os.homedir(), '.cache', 'lumicap');

export const buildRoot = path.join(repoRoot, 'build');

// Emscripten from Debian needs acorn & co from Debian's node modules.
export const emEnv = { ...process.env, NODE_PATH: '/usr/share/nodejs' };

export class StepError extends Error {}

export function fmtSeconds(ms) {
  return `${(ms / 1000).toFixed(1)} s`;
}

/** Runs fn as a numbered step and prints one line with its outcome and duration. */
export async function step(label, fn) {
  const t0 = Date.now();
  process.stdout.write(`[lumicap] ${label} ...\n`);
  const detail = await fn();
  process.stdout.write(`[lumicap] ${label}: ${detail || 'ok'} (${fmtSeconds(Date.now() - t0)})\n`);
}

export function sha256File(file) {
  return createHash('sha256').update(fs.readFileSync(file)).digest('hex');
}

export function sha256String(s) {
  return createHash('sha256').update(s).digest('hex');
}

/** Runs a command synchronously, throwing a StepError with its tail of output on failure. */
export function run(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { encoding: 'utf8', maxBuffer: 1 << 28, ...opts });
  if (r.error) throw new StepError(`${cmd}: ${r.error.message}`);
  if (r.status !== 0) {
    const tail = `${r.stdout || ''}${r.stderr || ''}`.split('\n').slice(-30).join('\n');
    throw new StepError(`'${cmd} ${args.join(' ')}' exited ${r.status}:\n${tail}`);
  }
  return r.stdout;
}

/**
 * Runs a long command with output to a log file, printing a heartbeat line with the
 * latest progress marker (for example ninja's "[12/345]") every `everyMs`.
 */
export function runLogged(cmd, args, { logFile, cwd, env, everyMs = 30000, label = cmd } = {}) {
  return new Promise((resolve, reject) => {
    fs.mkdirSync(path.dirname(logFile), { recursive: true });
    const out = fs.openSync(logFile, 'a');
    const child = spawn(cmd, args, { cwd, env, stdio: ['ignore', out, out] });
    const t0 = Date.now();
    const timer = setInterval(() => {
      const text = fs.readFileSync(logFile, 'utf8');
      const marks = text.match(/\[\d+\/\d+\]|\[\s*\d+%\]/g);
      const mark = marks ? marks[marks.length - 1] : '';
      process.stdout.write(`[lumicap]   ${label}: ${mark} ${fmtSeconds(Date.now() - t0)} (log: ${logFile})\n`);
    }, everyMs);
    child.on('error', (e) => {
      clearInterval(timer);
      reject(new StepError(`${cmd}: ${e.message}`));
    });
    child.on('close', (code) => {
      clearInterval(timer);
      fs.closeSync(out);
      if (code === 0) return resolve();
      const tail = fs.readFileSync(logFile, 'utf8').split('\n').slice(-40).join('\n');
      reject(new StepError(`${label} failed (exit ${code}); last lines of ${logFile}:\n${tail}`));
    });
  });
}

export function readStamp(file) {
  try {
    return fs.readFileSync(file, 'utf8');
  } catch {
    return null;
  }
}

export function writeStamp(file, value) {
  fs.mkdirSync(path.dirname(file), { recursive: true });
  fs.writeFileSync(file, value);
}

export function which(cmd) {
  const r = spawnSync('sh', ['-c', `command -v ${cmd}`], { encoding: 'utf8' });
  return r.status === 0 ? r.stdout.trim() : null;
}
