// Every way a session file can be bad, each with a code the tests assert on and a
// message a person can act on. Nothing here throws anything but SessionError.
// Messages are capped (untrustedText.ts): they may quote the file.
import { MAX_MESSAGE_CHARS, clipText } from '../common/untrustedText';

export type SessionErrorCode =
  | 'not-zip'
  | 'truncated-zip'
  | 'missing-manifest'
  | 'bad-json'
  | 'not-a-session'
  | 'unknown-version'
  | 'too-many-frames'
  | 'schema'
  | 'bad-intrinsics'
  | 'timestamps-out-of-order'
  | 'bad-pose'
  | 'bad-exposure'
  | 'bad-ground-truth'
  | 'missing-image'
  | 'frame-count-mismatch'
  | 'bad-image'
  | 'fetch-failed'
  | 'zip-limits'
  | 'duplicate-entry'
  | 'timestamp-gap'
  | 'image-too-large'
  | 'off-origin'
  | 'worker-failed';

export class SessionError extends Error {
  override name = 'SessionError';
  constructor(
    readonly code: SessionErrorCode,
    message: string,
  ) {
    super(clipText(message, MAX_MESSAGE_CHARS));
  }
}
