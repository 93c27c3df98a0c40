// Reads a session file off the main thread (SessionReader.fromBytesInWorker): unzip,
// manifest, checks. Answers with the manifest and the images it names (transferred),
// or the SessionError's code and message.
import { SessionError } from './sessionErrors';
import { SessionReader } from './sessionReader';
import type { SessionParseReply } from './sessionReader';

self.onmessage = (e: MessageEvent<{ bytes: ArrayBuffer }>) => {
  let reply: SessionParseReply;
  const transfer: Transferable[] = [];
  try {
    const r = SessionReader.fromBytes(new Uint8Array(e.data.bytes));
    const files = r.entries;
    for (const f of Object.values(files)) transfer.push(f.buffer as ArrayBuffer);
    reply = { ok: true, manifest: r.manifest, files };
  } catch (err) {
    reply = err instanceof SessionError ? { ok: false, code: err.code, message: err.message } : { ok: false, code: 'truncated-zip', message: `the session could not be read: ${(err as Error).message}` };
  }
  (self as unknown as Worker).postMessage(reply, transfer);
};
