// The training benchmark compiled to wasm, under Node (`make bench`): the same workload as
// `maddpg-e bench --json` (src/experiments/bench.rs), from the package that
// `wasm-pack build --target nodejs --out-dir target/pkg-node` writes, or from BENCH_PKG (the
// relaxed package, target/pkg-node-relaxed, under `node --experimental-wasm-relaxed-simd`).
// Usage: node bench/wasm-node.mjs [scale] [out.json]
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(import.meta.url);
const pkg = process.env.BENCH_PKG ? path.resolve(process.env.BENCH_PKG) : path.join(here, '../target/pkg-node');
const { bench_json } = require(path.join(pkg, 'maddpg_e.js'));
const scale = Number(process.argv[2] || 1);
const json = bench_json(scale);
if (process.argv[3]) fs.writeFileSync(process.argv[3], `${json}\n`);
console.log(json);
