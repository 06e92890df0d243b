// `make bench-browser` (issue 32, "time to learn in a tab"), a measurement, not a test: the
// page's defaults (MADDPG-E, fixed1, the browser preset, no teacher) in headless Chromium on
// each of BENCH_SEEDS (1-5), one after another, each trained to its end by bench.mjs; then the
// seconds from Train to 50 % rolling success and to the run's end, median and range over the
// seeds, beside the update rounds and environment steps per second. Each seed's report is
// target/bench/browser-seedS.json, the summary target/bench/browser.json (BENCH_REUSE=1 reads
// the seeds already there instead of rerunning them). Run it on an idle machine: a tab's speed
// is the machine's.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const outDir = path.resolve(here, '../../target/bench');
fs.mkdirSync(outDir, { recursive: true });
const spec = process.env.BENCH_SEEDS || '1-5';
const seeds = spec.split(',').flatMap((p) => {
  const [a, b] = p.split('-').map(Number);
  return b === undefined ? [a] : Array.from({ length: b - a + 1 }, (_, k) => a + k);
});
if (!seeds.length || seeds.some((s) => !Number.isInteger(s) || s < 0)) {
  console.error(`BENCH_SEEDS = ${spec} is not a list of seeds (write 1-5 or 1,3,7)`);
  process.exit(2);
}
// The lowest rolling success after the first 50 %, from the full per-episode series where the
// report has it (the once-a-second samples can miss a dip between two of them).
const lowest = (r) => r.learners?.min_after ?? r.min_after;
const reports = [];
for (const seed of seeds) {
  const file = path.join(outDir, `browser-seed${seed}.json`);
  let r;
  if (process.env.BENCH_REUSE === '1' && fs.existsSync(file)) {
    // BENCH_REUSE=1: a seed measured before (an interrupted sweep) is read, not rerun.
    r = JSON.parse(fs.readFileSync(file, 'utf8'));
  } else {
    const text = execFileSync('node', [path.join(here, 'bench.mjs')], {
      env: { ...process.env, SEED: String(seed), BENCH_TO_END: '1' },
      encoding: 'utf8',
      stdio: ['ignore', 'pipe', 'inherit'],
    });
    r = JSON.parse(text.trim().split('\n').pop());
    fs.writeFileSync(file, `${JSON.stringify(r)}\n`);
  }
  console.error(`seed ${seed}: 50 % at ${r.reached ? `${r.reached.seconds} s (episode ${r.reached.episodes})` : 'never'}, `
    + `lowest after ${lowest(r) ?? '-'}, end at ${r.end_seconds ?? '-'} s, ${r.mean_updates_per_sec} rounds/s, ${r.mean_steps_per_sec} steps/s`);
  reports.push({ seed, ...r });
}
const stats = (xs) => {
  const v = xs.filter((x) => Number.isFinite(x)).sort((a, b) => a - b);
  if (!v.length) return null;
  const mid = v.length % 2 ? v[(v.length - 1) / 2] : (v[v.length / 2 - 1] + v[v.length / 2]) / 2;
  return { median: mid, min: v[0], max: v[v.length - 1], n: v.length };
};
const summary = {
  query: reports[0]?.query.replace(/seed=\d+/, 'seed=S'),
  seeds,
  // A seed that never reached 50 % counts as censored, not as a time.
  to_50_seconds: stats(reports.map((r) => r.reached?.seconds)),
  reached_50: reports.filter((r) => r.reached).length,
  // Issue 29's Chromium goal, seed by seed: 50 % within 5 minutes, and above 40 % from then on.
  reached_50_within_300_s: reports.filter((r) => r.reached && r.reached.seconds <= 300).length,
  stayed_above_40: reports.filter((r) => r.reached && lowest(r) > 0.4).length,
  min_after: stats(reports.map(lowest)),
  to_end_seconds: stats(reports.map((r) => r.end_seconds)),
  updates_per_sec: stats(reports.map((r) => r.mean_updates_per_sec)),
  steps_per_sec: stats(reports.map((r) => r.mean_steps_per_sec)),
  raf_p95_ms: stats(reports.map((r) => r.raf_p95_ms)),
};
fs.writeFileSync(path.join(outDir, 'browser.json'), `${JSON.stringify({ summary, reports }, null, 1)}\n`);
console.log(JSON.stringify(summary));
