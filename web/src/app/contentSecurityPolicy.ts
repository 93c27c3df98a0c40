// The app's Content-Security-Policy (production build: vite.config.ts puts it in each
// page). Everything comes from the page's own origin; nothing is sent anywhere else.
//   script-src 'wasm-unsafe-eval'  compiling the core's WebAssembly; no 'unsafe-eval':
//                                   the core is linked with -sDYNAMIC_EXECUTION=0, so
//                                   embind builds no functions from strings
//   blob: and data:                 decoded images, the recording's download, workers
//   connect-src 'self'              fetch only from the origin (sameOrigin.ts checks first)
export const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "style-src 'self'",
  "img-src 'self' blob: data:",
  "media-src 'self' blob:",
  "connect-src 'self' blob: data:",
  "worker-src 'self' blob:",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
].join('; ');

/**
 * The model-viewer example's policy: the same, with inline styles allowed. <model-viewer>
 * (lit) sizes its shadow DOM with style attributes, which style-src 'self' blocks (the
 * element then lays out wrongly). Styles cannot run script; scripts stay 'self' only.
 */
export const MODEL_VIEWER_CONTENT_SECURITY_POLICY = CONTENT_SECURITY_POLICY.replace("style-src 'self'", "style-src 'self' 'unsafe-inline'");
