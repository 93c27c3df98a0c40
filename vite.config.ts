import basicSsl from '@vitejs/plugin-basic-ssl';
import { defineConfig } from 'vite';

// LUMICAP_HTTPS=1 (set by `npm start -- --host`) serves over HTTPS with a self-signed
// certificate: WebXR needs a secure context on a phone.
const https = process.env.LUMICAP_HTTPS === '1';

export default defineConfig({
  root: 'web',
  publicDir: 'public',
  plugins: https ? [basicSsl()] : [],
  build: {
    outDir: '../build/web',
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,
    // Two entries: the app (index.html) and the lab (lab.html: eval, bench and test
    // helpers), so the app's bundle holds none of the lab's code.
    rollupOptions: { input: { app: 'web/index.html', lab: 'web/lab.html' } },
  },
  server: { port: 5173, strictPort: false, fs: { allow: ['..'] } },
  preview: { port: 4173, strictPort: true },
});
