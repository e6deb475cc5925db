import { defineConfig } from 'vite';

export default defineConfig({
  // `vite` (dev) forwards the API to a locally running `quadlab serve --port 8080`.
  server: { proxy: { '/api': 'http://127.0.0.1:8080' } },
  build: {
    outDir: 'dist',
    chunkSizeWarningLimit: 600, // three.js alone is ~530 kB minified (~130 kB gzip)
    rollupOptions: {
      // three is most of the bundle; its own chunk caches across app releases.
      output: { manualChunks: { three: ['three'], charts: ['uplot', 'lil-gui'] } },
    },
  },
});
