// The browser benchmark (`make bench-browser`), not a test: in headless Chromium, the page's
// defaults (MADDPG-E, fixed1, the browser preset, no teacher; ALGO, EXP and SEED change them)
// train until the rolling success rate (last 100 episodes) reaches BENCH_REACH (0.5, issue 29's
// goal), or the preset's episodes run out. Reports env steps/s and update rounds/s, the wall
// time to BENCH_REACH, and the 95th percentile of requestAnimationFrame intervals while
// training. With BENCH_TO_END=1 the run goes on to its end and the report adds the lowest
// rolling success after the first crossing (`min_after`: issue 29's "stays above 40 % to the
// end") and the seconds from Train to the last episode (`end_seconds`, sampled each second).
// bench-seeds.mjs runs it over several seeds (`make bench-browser`). A run with the opt-in teacher's demonstrations (TEACHER=1) would cross on the script's
// episodes; `learners` gives the same from the full per-episode series over the windows of 100
// that start after the last demonstration: the first episode at BENCH_REACH, its time (the
// first sample past it), the lowest after it and the last.
import { serve, browser } from './harness.mjs';

const LIMIT_MS = Number(process.env.BENCH_LIMIT_MS || 15 * 60 * 1000);
const REACH = Number(process.env.BENCH_REACH || 0.5);
const env = (k, d) => process.env[k] || d;
const query = `algo=${env('ALGO', 'maddpg-e')}&exp=${env('EXP', 'fixed1')}&preset=browser` +
  `&seed=${env('SEED', 1)}&speed=fast${process.env.TEACHER === '1' ? '&teacher=1' : ''}`;
const server = await serve();
const chrome = await browser();
try {
  const page = await chrome.newPage({ viewport: { width: 1280, height: 900 } });
  await page.goto(`${server.url}?${query}`);
  await page.waitForFunction(() => window.__playground.runs[0]);
  const t0 = Date.now();
  await page.getByTestId('train').click();
  const toEnd = process.env.BENCH_TO_END === '1';
  let reached = null;
  let endSeconds = null; // when the run's last episode was in
  let minAfter = null;
  let last = null;
  const rates = [];
  const timeline = []; // [seconds, episodes] per sample
  while (Date.now() - t0 < LIMIT_MS) {
    await page.waitForTimeout(1000);
    last = await page.evaluate(() => {
      const s = window.__playground;
      const r = s.runs[0];
      const recent = r.data.score.slice(-100);
      return {
        episodes: r.n,
        success100: recent.length ? recent.filter((x) => x > 0).length / recent.length : 0,
        stepsPerSec: s.status?.stepsPerSec,
        updatesPerSec: s.status?.updatesPerSec,
        finished: s.status?.finished,
      };
    });
    if (last.stepsPerSec) rates.push(last);
    timeline.push([(Date.now() - t0) / 1000, last.episodes]);
    if (reached !== null) minAfter = Math.min(minAfter, last.success100);
    if (last.episodes >= 100 && last.success100 >= REACH && reached === null) {
      reached = { seconds: (Date.now() - t0) / 1000, episodes: last.episodes };
      minAfter = last.success100;
      if (!toEnd) break;
    }
    if (last.finished) {
      endSeconds = (Date.now() - t0) / 1000;
      break;
    }
  }
  const { scores, demos } = await page.evaluate(() => {
    const s = window.__playground;
    return { scores: Array.from(s.runs[0].data.score), demos: s.config.train.demo_episodes };
  });
  let learners = null;
  if (toEnd && scores.length >= demos + 100) {
    const ok = scores.map((x) => (x > 0 ? 1 : 0));
    let first = null;
    let min = null;
    let rolling = 0;
    for (let i = demos; i < ok.length; i++) {
      rolling += ok[i] - (i - 100 >= demos ? ok[i - 100] : 0);
      if (i - demos + 1 < 100) continue;
      const r = rolling / 100;
      if (first === null && r >= REACH) { first = i + 1; min = r; }
      if (first !== null) min = Math.min(min, r);
    }
    const at = first && timeline.find(([, n]) => n >= first);
    learners = {
      demo_episodes: demos,
      first_reach_episode: first,
      first_reach_seconds: at ? at[0] : null,
      min_after: min,
      at_end: rolling / 100,
    };
  }
  const raf = await page.evaluate(() => window.__playground.rafIntervals.slice(-1000));
  raf.sort((a, b) => a - b);
  const p95 = raf[Math.floor(0.95 * (raf.length - 1))];
  const mean = (k) => rates.reduce((s, r) => s + r[k], 0) / Math.max(1, rates.length);
  console.log(JSON.stringify({
    query,
    reach: REACH,
    reached,
    ...(toEnd ? { min_after: minAfter, learners, end_seconds: endSeconds } : {}),
    final: last,
    mean_steps_per_sec: Math.round(mean('stepsPerSec')),
    mean_updates_per_sec: Number(mean('updatesPerSec').toFixed(1)),
    raf_p95_ms: Number(p95.toFixed(1)),
    raf_samples: raf.length,
  }));
} finally {
  await chrome.close();
  server.stop();
}
