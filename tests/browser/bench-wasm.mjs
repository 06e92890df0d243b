// The training benchmark of `make bench` (src/experiments/bench.rs: env steps, update rounds at
// batch 1024 and 256, one action, one `browser` episode) in headless Chromium, in a module
// worker as the page trains: the same wasm package the page loads (`pkg/`, built by `make
// dist`), or the one in BENCH_PKG (the relaxed package, target/pkg-web-relaxed), served from
// loopback. Not a test. Usage: node tests/browser/bench-wasm.mjs [scale] [out.json]
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { browser } from './harness.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const PKG = process.env.BENCH_PKG ? path.resolve(process.env.BENCH_PKG) : path.resolve(here, '../../pkg');
const scale = Number(process.argv[2] || 1);
if (!fs.existsSync(path.join(PKG, 'maddpg_e.js'))) throw new Error(`${PKG} has no maddpg_e.js: run make dist (or make pkg-relaxed) first`);
const TYPES = { '.js': 'text/javascript', '.wasm': 'application/wasm' };
const WORKER = `import init, { bench_json } from '/maddpg_e.js';
onmessage = async (e) => { await init(); postMessage(bench_json(e.data)); };`;
const PAGE = `<!doctype html><script type="module">
const w = new Worker('/bench-worker.js', { type: 'module' });
window.result = new Promise((resolve, reject) => {
  w.onmessage = (e) => resolve(e.data);
  w.onerror = (e) => reject(new Error(e.message || 'the worker failed'));
});
w.postMessage(${scale});
</script>`;

const server = http.createServer((req, res) => {
  const name = new URL(req.url, 'http://x').pathname;
  if (name === '/' || name === '/bench-worker.js') {
    const [type, body] = name === '/' ? ['text/html', PAGE] : ['text/javascript', WORKER];
    res.writeHead(200, { 'content-type': type }).end(body);
    return;
  }
  const file = path.join(PKG, path.normalize(name));
  if (!file.startsWith(PKG) || !fs.existsSync(file)) {
    res.writeHead(404).end();
    return;
  }
  res.writeHead(200, { 'content-type': TYPES[path.extname(file)] || 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const chrome = await browser();
try {
  const page = await chrome.newPage();
  await page.goto(`http://127.0.0.1:${server.address().port}/`);
  const json = JSON.parse(await page.evaluate(() => window.result));
  json.target = 'wasm-chromium';
  json.browser = chrome.version();
  const text = JSON.stringify(json);
  if (process.argv[3]) fs.writeFileSync(process.argv[3], `${text}\n`);
  console.log(text);
} finally {
  await chrome.close();
  server.close();
}
