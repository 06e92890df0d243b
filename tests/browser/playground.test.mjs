// The page in a real Chromium: it loads cleanly, trains, draws, pauses, survives a corrupt
// model file and exports the SPEC's CSV columns.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { session } from './session.mjs';

// SPEC section 5, written out here independently of the Rust constant it checks.
// SPEC 5's columns, then the learning diagnostics (closest approach, blocked steps, Q, reward
// scale, gradient norms before clipping).
const SPEC_COLUMNS = 'episode,algorithm,experiment,seed,return_total,return_ext,score,search_time,steps,collisions,K_joy,K_sad,K_fear,r_sad,H_change,H,E,C_raw,C,intrinsic_mean,critic_loss,actor_loss,icm_loss,noise_sigma'
  + ',closest,blocked,q_mean,reward_abs,critic_grad,actor_grad';

let page;
const problems = [];

const count = async () => Number(await page.getByTestId('episode-count').textContent());
async function until(what, fn, ms = 60000) {
  const t0 = Date.now();
  while (Date.now() - t0 < ms) {
    if (await fn()) return;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`timed out waiting for ${what}`);
}

// One page for every test of the file, opened once the session's server and browser are up.
session(async (s) => {
  const ctx = await s.chrome.newContext({ acceptDownloads: true, viewport: { width: 1280, height: 900 } });
  page = await ctx.newPage();
  page.on('console', (m) => m.type() === 'error' && problems.push(`console: ${m.text()}`));
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  // A fixed1 MADDPG-E run from scratch (the URL names the algorithm, so no pretrained model).
  await page.goto(`${s.server.url}?algo=maddpg-e&exp=fixed1&preset=browser&seed=1&speed=fast`);
  await until('the worker', () => page.evaluate(() => !!window.__playground.schema));
});

test('the page loads with no console error', async () => {
  await page.waitForTimeout(500);
  assert.deepEqual(problems, []);
});

test('training advances the episode count, the canvas changes and the charts gain points', async () => {
  const canvas = () => page.evaluate(() => document.querySelector('[data-testid=arena]').toDataURL());
  const before0 = await canvas();
  await page.getByTestId('train').click();
  await until('5 episodes', async () => (await count()) >= 5);
  assert.notEqual(await canvas(), before0);
  await until('chart points', () => page.evaluate(() => window.__playground.charts.plots.reward.data[0].length >= 5
    && window.__playground.charts.plots.emotion.data[3].length >= 5));
  const emotion = await page.evaluate(() => {
    const p = window.__playground.charts.plots.emotion;
    return { labels: p.series.map((s) => s.label), points: p.data[1].length, e: p.data[2].length, c: p.data[3].length };
  });
  assert.deepEqual(emotion.labels.slice(1), ['H', 'E', 'C']);
  assert.ok(emotion.points >= 5 && emotion.e >= 5 && emotion.c >= 5, JSON.stringify(emotion));
  const explainer = await page.getByTestId('explainer').textContent();
  assert.match(explainer, /eq\. 11/);
  assert.match(await page.getByTestId('success-rate').textContent(), /%/);
});

test('pause stops the count', async () => {
  await page.getByTestId('pause').click();
  await page.waitForTimeout(300);
  const a = await count();
  await page.waitForTimeout(1500);
  assert.equal(await count(), a);
});

test('a corrupt model file shows an error and training goes on', async () => {
  await page.getByTestId('load-model').setInputFiles({ name: 'broken.safetensors', mimeType: 'application/octet-stream', buffer: Buffer.from('this is not a model') });
  await until('the error', async () => /bad checkpoint/.test(await page.getByTestId('error').textContent()), 10000);
  const a = await count();
  await page.getByTestId('train').click();
  await until('more episodes', async () => (await count()) > a + 2);
  await page.getByTestId('pause').click();
});

test('CSV export downloads the SPEC columns, one row per episode', async () => {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-csv').click()]);
  const text = fs.readFileSync(await download.path(), 'utf8').trim().split('\n');
  assert.equal(text[0], SPEC_COLUMNS);
  assert.ok(text.length - 1 >= 5);
  const first = text[1].split(',');
  assert.equal(first[0], '1');
  assert.equal(first[1], 'maddpg-e');
  assert.equal(first[2], 'fixed1');
});

test('the model downloads as safetensors and loads back', async () => {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('save-model').click()]);
  const file = await download.path();
  assert.ok(fs.statSync(file).size > 1000);
  await page.evaluate(() => (document.querySelector('[data-testid=error]').textContent = ''));
  await page.getByTestId('load-model').setInputFiles(file);
  await until('loaded', async () => /model loaded \(1\)/.test(await page.getByTestId('model-status').textContent()), 10000);
  assert.equal(await page.getByTestId('error').textContent(), '');
});

test('a pretrained team loads with one click; bad seeds are refused; no console errors', async () => {
  await page.getByTestId('pretrained').click();
  await until('loaded', async () => /model loaded \(2\)/.test(await page.getByTestId('model-status').textContent()), 10000);
  await page.getByTestId('seed').fill('-3');
  await page.getByTestId('seed').dispatchEvent('change');
  assert.match(await page.getByTestId('error').textContent(), /seed = -3 is outside/);
  assert.deepEqual(problems, []);
});

test('play mode: the arrow keys steer the target against the chasers, emotion panel live', async () => {
  await page.getByTestId('play').click();
  await until('play frames', () => page.evaluate(() => window.__playground.view.kind === 'play'), 10000);
  const targetX = () => page.evaluate(() => {
    const s = window.__playground;
    const f = s.schema.frame;
    return s.view.cur[f.header.length + 3 * f.entity_fields.length + f.entity_fields.indexOf('x')];
  });
  const x0 = await targetX();
  await page.keyboard.down('ArrowRight');
  await page.waitForTimeout(1200);
  await page.keyboard.up('ArrowRight');
  assert.ok((await targetX()) !== x0, 'the target moved');
  assert.match(await page.getByTestId('explainer').textContent(), /now \(play\)/);
  await page.getByTestId('play').click();
});

test('compare mode trains all three algorithms side by side', async () => {
  // The seed is still the invalid -3 of an earlier test: compare refuses to start with it.
  await page.getByTestId('compare').click();
  assert.equal(await page.getByTestId('compare').getAttribute('aria-pressed'), 'false');
  await page.getByTestId('seed').fill('1');
  await page.getByTestId('compare').click();
  await until('three runs', () => page.evaluate(() => window.__playground.runs.filter(Boolean).length === 3), 20000);
  await page.getByTestId('train').click();
  await until('every run has rows', () => page.evaluate(() => window.__playground.runs.every((r) => r.n >= 3)));
  await until('overlaid curves', () => page.evaluate(() => window.__playground.charts.plots.reward.data.length === 4
    && window.__playground.charts.plots.reward.data[0].length >= 3));
  const labels = await page.evaluate(() => window.__playground.charts.plots.reward.series.map((s) => s.label));
  assert.deepEqual(labels.slice(1), ['maddpg return_ext', 'maddpg-icm return_ext', 'maddpg-e return_ext']);
  await page.getByTestId('pause').click();
  assert.deepEqual(problems, []);
});

test('a team of 5 chasers trains on random starts, drawn from its own frame layout', async () => {
  await page.getByTestId('compare').click(); // back to one run
  await page.getByTestId('experiment').selectOption('fixed1');
  await page.getByTestId('chasers').selectOption('5');
  // Table 3's fixed starts place 3 chasers: the page moves to random starts and says why.
  assert.equal(await page.getByTestId('experiment').inputValue(), 'random');
  assert.match(await page.getByTestId('notice').textContent(), /5 chasers play on random starts/);
  await until('the 5-chaser run', () => page.evaluate(() => window.__playground.schema.world.chasers === 5
    && window.__playground.config.world.chasers === 5), 20000);
  const kinds = await page.evaluate(() => window.__playground.schema.frame.entity_kinds);
  assert.deepEqual(kinds, ['chaser', 'chaser', 'chaser', 'chaser', 'chaser', 'target', 'obstacle', 'obstacle']);
  assert.match(page.url(), /chasers=5/);
  const canvas = () => page.evaluate(() => document.querySelector('[data-testid=arena]').toDataURL());
  const c0 = await canvas();
  await page.getByTestId('train').click();
  await until('5 episodes', async () => (await count()) >= 5);
  await until('a greedy replay of the right length', () => page.evaluate(() => {
    const s = window.__playground;
    return s.view.frames && s.view.frames.length % s.schema.frame.len === 0 && s.view.n >= 2;
  }));
  assert.notEqual(await canvas(), c0);
  await page.getByTestId('pause').click();
  // SCREENSHOTS=folder: the README's picture of the page with 5 chasers.
  if (process.env.SCREENSHOTS) await page.getByTestId('arena').screenshot({ path: `${process.env.SCREENSHOTS}/five-chasers.png` });
  assert.deepEqual(problems, []);
});
