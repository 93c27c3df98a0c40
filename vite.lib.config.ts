// The library build (beside the app's): lumicap as ES modules, build/lib/lumicap.js (capture,
// probe lighting, exports) and build/lib/lumicap-three.js (the three.js adapter), with the
// wasm core and the session worker as files next to them, found through import.meta.url
// (base './'), so the folder can be served from anywhere. three.js is the user's own copy
// (external: the exports use its EXR writer, the adapter its PMREM); type declarations
// come from tsc (tsconfig.lib.json) into build/lib/types.
import { defineConfig } from 'vite';

export default defineConfig({
  root: 'web',
  base: './',
  publicDir: false,
  build: {
    outDir: '../build/lib',
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,
    copyPublicDir: false,
    rollupOptions: {
      input: { lumicap: 'web/src/lib/index.ts', 'lumicap-three': 'web/src/lib/three.ts' },
      preserveEntrySignatures: 'strict',
      external: [/^three($|\/)/],
      output: { entryFileNames: '[name].js', chunkFileNames: 'chunks/[name]-[hash].js', assetFileNames: 'assets/[name]-[hash][extname]' },
    },
  },
  worker: { format: 'es' },
});
