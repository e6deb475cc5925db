import { defineConfig } from 'vite';
import { compression } from 'vite-plugin-compression2';

export default defineConfig({
  // .br and .gz beside every text asset, made once here: the server sends them as they are
  // (Content-Encoding) instead of compressing three.js on every request.
  plugins: [compression({ algorithms: ['gzip', 'brotliCompress'], logLevel: 'silent' })],
  // `vite` (dev) forwards the API to a locally running `quadlab serve --port 8080 --allow-host
  // localhost:5173`: the requests keep the dev server's Host and Origin, which quadlab must know.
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
