import { defineConfig } from 'vite';

// The wasm package is built by wasm-pack into ../pkg (outside this folder), so the dev server
// may read one level up. `base: './'` keeps every path relative in the production build.
export default defineConfig({
  root: '.',
  base: './',
  server: {
    host: 'localhost',
    port: Number(process.env.PORT || 8080),
    strictPort: true,
    fs: { allow: ['..'] },
  },
  build: { outDir: 'dist', target: 'es2022' },
});
