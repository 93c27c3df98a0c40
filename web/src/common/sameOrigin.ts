// URLs from the page's query or from a file (a glTF's external URIs) are fetched only
// from the page's own origin: a link must not make the app fetch from another site or
// the local network. Files the user picks are read directly, not fetched.
import { clipText } from './untrustedText';

export class OriginError extends Error {
  override name = 'OriginError';
}

/** `raw` resolved against `base`; throws OriginError unless it has `base`'s origin. */
export function sameOriginUrl(raw: string, base: string): URL {
  let url: URL;
  try {
    url = new URL(raw, base);
  } catch {
    throw new OriginError(`${JSON.stringify(clipText(raw, 120))} is not a valid URL`);
  }
  const origin = new URL(base).origin;
  if (url.origin !== origin) {
    throw new OriginError(`${clipText(url.href, 120)} is not on this page's origin (${origin}): only same-origin URLs are fetched; open a file from your device instead`);
  }
  return url;
}
