// Shared set-up of the browser tests and the browser benchmark: serve www/dist (the production
// build) with `vite preview` on a free loopback port, and drive Debian's Chromium.
import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import path from 'node:path';
import net from 'node:net';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const WWW = path.resolve(here, '../../www');
const require = createRequire(path.join(WWW, 'package.json'));
const { chromium } = require('playwright-core');

function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
    s.on('error', reject);
  });
}

export async function serve() {
  const port = await freePort();
  const vite = path.join(WWW, 'node_modules/.bin/vite');
  // --bypass-lock: a preview left over from an interrupted run must not block this one.
  const proc = spawn(vite, ['preview', '--host', '127.0.0.1', '--port', String(port), '--strictPort', '--bypass-lock'], {
    cwd: WWW,
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  process.on('exit', () => proc.kill());
  const url = `http://127.0.0.1:${port}/`;
  for (let i = 0; i < 300; i++) {
    try {
      const res = await fetch(url);
      if (res.ok) return { url, stop: () => proc.kill() };
    } catch {
      // not up yet
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  proc.kill();
  throw new Error('vite preview did not start');
}

export async function browser() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

/** Polls `fn` (evaluated in the page, with `arg`) until it is truthy, or fails after `ms`. */
export async function until(page, what, fn, ms = 60000, arg = undefined) {
  const t0 = Date.now();
  while (Date.now() - t0 < ms) {
    if (await page.evaluate(fn, arg)) return;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`timed out waiting for ${what}`);
}

/**
 * A fresh page at `url` that collects console errors and page errors, once its worker has sent
 * the schema and the config. Returns it with the problems and a close().
 */
export async function openPage(chrome, url, { viewport = { width: 1400, height: 1000 }, downloads = false } = {}) {
  const ctx = await chrome.newContext({ viewport, acceptDownloads: downloads });
  const page = await ctx.newPage();
  const problems = [];
  page.on('console', (m) => m.type() === 'error' && problems.push(`console: ${m.text()}`));
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  await page.goto(url);
  await until(page, 'the worker', () => !!window.__playground.schema && !!window.__playground.config);
  return { page, problems, close: () => ctx.close() };
}
