// `make bench BENCH_CHROMIUM=1`'s Chromium part at a small scale: the page's wasm package runs
// the benchmark workload in a module worker and writes every key the native and Node ones do.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));

function benchInChromium(env) {
  const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'bench-chromium-')), 'wasm-chromium.json');
  execFileSync('node', [path.join(here, 'bench-wasm.mjs'), '0.02', out], {
    stdio: ['ignore', 'ignore', 'inherit'],
    env: { ...process.env, ...env },
  });
  return JSON.parse(fs.readFileSync(out, 'utf8'));
}

test('the benchmark runs in Chromium and writes every key', () => {
  const j = benchInChromium({});
  assert.equal(j.target, 'wasm-chromium');
  assert.equal(j.roofline.product_kernel, 'simd128');
  for (const key of ['env_steps_per_s', 'act_us', 'episode_ms', 'icm_bonus_us', 'icm_update_ms']) {
    assert.ok(Number.isFinite(j[key]) && j[key] > 0, `${key} = ${j[key]}`);
  }
  for (const batch of ['1024', '256']) {
    assert.ok(j.update_rounds_per_s[batch] > 0, `update_rounds_per_s[${batch}]`);
  }
  assert.match(j.browser, /^\d+\./);
});

// `make pkg-relaxed`'s web package: Chromium validates its relaxed-SIMD instructions, and the
// build's products are the relaxed kernel's, not the ordered one's.
test('the relaxed package runs in Chromium with the relaxed kernel', () => {
  const j = benchInChromium({ BENCH_PKG: path.resolve(here, '../../target/pkg-web-relaxed') });
  assert.equal(j.roofline.product_kernel, 'simd128-relaxed');
  assert.equal(j.roofline.peak_kernel, 'simd128-relaxed');
  for (const batch of ['1024', '256']) {
    assert.ok(j.update_rounds_per_s[batch] > 0, `update_rounds_per_s[${batch}]`);
  }
});
