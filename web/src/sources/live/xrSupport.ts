// What live AR needs from the browser, detected up front so the page can say exactly
// what is missing (and offer the replay/synthetic demo instead).
export const LIVE_OPTIONAL_FEATURES = ['local-floor', 'camera-access', 'hit-test', 'dom-overlay', 'anchors', 'light-estimation'] as const;

export interface XrSupport {
  ok: boolean;
  /** Why live AR cannot start here (for the page), when !ok. */
  reason: string;
}

export async function detectImmersiveAr(): Promise<XrSupport> {
  if (!window.isSecureContext) return { ok: false, reason: 'Live AR needs a secure context (HTTPS): start the server with `npm start -- --host` and open its https:// address.' };
  const xr = (navigator as Navigator & { xr?: XRSystem }).xr;
  if (!xr) return { ok: false, reason: 'This browser has no WebXR (navigator.xr is missing). Use Chrome on an ARCore-capable Android phone.' };
  let supported = false;
  try {
    supported = await xr.isSessionSupported('immersive-ar');
  } catch (e) {
    return { ok: false, reason: `WebXR refused to say whether AR is supported: ${(e as Error).message}` };
  }
  if (!supported) return { ok: false, reason: 'This device or browser does not support immersive AR sessions (WebXR immersive-ar). Use Chrome on an ARCore-capable Android phone.' };
  return { ok: true, reason: '' };
}

/** A user-facing explanation of a failed requestSession. */
export function explainSessionError(e: unknown): string {
  const err = e as DOMException;
  if (err?.name === 'NotAllowedError' || err?.name === 'SecurityError') return `AR was not allowed (${err.message || err.name}): the camera or motion permission was denied. Allow them in the site settings and try again.`;
  if (err?.name === 'NotSupportedError') return `AR could not start: a required feature is not supported here (${err.message || err.name}).`;
  return `AR could not start: ${err?.message ?? String(e)}`;
}
