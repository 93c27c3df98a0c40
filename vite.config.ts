import fs from 'node:fs';
import path from 'node:path';
import basicSsl from '@vitejs/plugin-basic-ssl';
import { type Plugin, defineConfig } from 'vite';
import { THREE_DRACO_FILES, THREE_DRACO_PATH } from './web/src/lab/threeDraco';
import { CONTENT_SECURITY_POLICY, MODEL_VIEWER_CONTENT_SECURITY_POLICY } from './web/src/app/contentSecurityPolicy';

// LUMICAP_HTTPS=1 (set by `npm start -- --host`) serves over HTTPS with a self-signed
// certificate: WebXR needs a secure context on a phone.
const https = process.env.LUMICAP_HTTPS === '1';

// The production build's pages carry the Content-Security-Policy as a meta tag, so it
// travels with the files to any static host. The dev server (npm start) has none: its
// module reloading needs inline scripts.
const cspMeta: Plugin = {
  name: 'lumicap-csp',
  apply: 'build',
  transformIndexHtml: (_html, ctx) => [
    { tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: ctx.path.endsWith('model-viewer.html') ? MODEL_VIEWER_CONTENT_SECURITY_POLICY : CONTENT_SECURITY_POLICY }, injectTo: 'head-prepend' },
  ],
};

// three.js's Draco decoder (Google's wasm build, shipped with three) for the lab's
// three.js reference renders of Draco models (web/src/lab/modelRenders.ts), served at a
// fixed path rather than as hashed assets. lumicap itself decodes Draco in its own core.
const threeDraco: Plugin = {
  name: 'lumicap-three-draco',
  configureServer(server) {
    server.middlewares.use((req, res, next) => {
      const name = (req.url ?? '').split('?')[0]!.split(`/${THREE_DRACO_PATH}`)[1];
      if (!name || !THREE_DRACO_FILES.includes(name)) return next();
      res.setHeader('Content-Type', name.endsWith('.wasm') ? 'application/wasm' : 'text/javascript');
      res.end(fs.readFileSync(path.resolve('node_modules/three/examples/jsm/libs/draco', name)));
    });
  },
  generateBundle() {
    for (const name of THREE_DRACO_FILES) this.emitFile({ type: 'asset', fileName: `${THREE_DRACO_PATH}${name}`, source: fs.readFileSync(path.resolve('node_modules/three/examples/jsm/libs/draco', name)) });
  },
};

export default defineConfig({
  root: 'web',
  publicDir: 'public',
  plugins: [cspMeta, threeDraco, ...(https ? [basicSsl()] : [])],
  build: {
    outDir: '../build/web',
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,
    // Two entries: the app (index.html) and the lab (lab.html: eval, bench and test
    // helpers), so the app's bundle holds none of the lab's code.
    // The examples (web/examples/) use only the library's entries, as a user's page would.
    rollupOptions: { input: { app: 'web/index.html', lab: 'web/lab.html', threeExample: 'web/examples/three.html', modelViewerExample: 'web/examples/model-viewer.html' } },
  },
  // Pages by their own paths, no single-page fallback: a missing file is a 404, not the
  // app's index page (a model's missing .bin came back as 6845 bytes of HTML).
  appType: 'mpa',
  // Module workers (session reading off the main thread), code-split like the pages.
  worker: { format: 'es' },
  server: { port: 5173, strictPort: false, fs: { allow: ['..'] } },
  preview: { port: 4173, strictPort: true },
});
