// The page at first sight, in a real Chromium: reference curves before any training, compare
// that starts with one click, links that never break the page, a phone width without
// horizontal scroll, and the emotion sandbox against eqs. 10-14 worked out here.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { WWW, until } from './harness.mjs';
import { session } from './session.mjs';

const s = session();
const SHOTS = process.env.SCREENSHOTS; // a folder: write the README's screenshots there

const open = (query = '', viewport = { width: 1400, height: 1000 }) => s.open(query, { viewport });

test('the reference curves are drawn before any training, with a sentence under each chart', async () => {
  const { page, problems, close } = await open();
  await until(page, 'the reference', () => !!window.__playground.reference && !!window.__playground.charts.plots.reward);
  const info = await page.evaluate(() => {
    const s = window.__playground;
    return {
      episodes: Number(document.querySelector('[data-testid=episode-count]').textContent),
      algos: s.charts.referenceCurves('reward').map((c) => c.name).sort(),
      xmax: s.charts.plots.reward.scales.x.max,
      sentence: document.querySelector('.chart-ref').textContent,
      shipped: s.reference.algorithms['maddpg-e'].episode.length,
      demos: s.charts.demos,
    };
  });
  // No teacher on arrival: the run trains on the rewards alone, nothing is shaded; the shipped
  // reference was made without the teacher too, so its sentence names none.
  assert.equal(info.demos, 0);
  assert.doesNotMatch(info.sentence, /teacher/);
  assert.equal(info.episodes, 0);
  assert.deepEqual(info.algos, ['maddpg', 'maddpg-e', 'maddpg-icm']);
  assert.ok(info.xmax >= 10000, `x spans the reference's 10,000 episodes (${info.xmax})`);
  assert.ok(info.shipped >= 30);
  assert.match(info.sentence, /mean ± 1 std over \d+ seeds/);
  // Drawn: the chart's pixels change when the reference is taken away.
  const pixels = () => page.evaluate(() => document.querySelector('[data-testid=chart-reward] canvas').toDataURL());
  const withRef = await pixels();
  await page.evaluate(() => { window.__playground.charts.setReference(null); window.__playground.charts.redraw(); });
  assert.notEqual(await pixels(), withRef);
  // The arena replays the pretrained team with the steps counted.
  await until(page, 'the step count', () => /step \d+ of \d+/.test(document.querySelector('[data-testid=step-count]').textContent), 20000);
  if (SHOTS) {
    await page.evaluate(() => { window.__playground.charts.setReference(window.__playground.reference); window.__playground.charts.redraw(); });
    await page.waitForTimeout(1500);
    await page.screenshot({ path: path.join(SHOTS, 'first-visit-wide.png'), fullPage: false });
  }
  assert.deepEqual(problems, []);
  await close();
});

test('one click on compare shows three runs training within a minute; the arena follows any', async () => {
  const { page, problems, close } = await open('?algo=maddpg-e&exp=fixed1&preset=browser&seed=2&speed=fast');
  await page.getByTestId('compare').click();
  await until(page, 'three runs with rows', () => {
    const r = window.__playground.runs;
    return r.length === 3 && r.every((x) => x && x.n >= 1);
  }, 60000);
  assert.match(await page.getByTestId('compare-note').textContent(), /side by side on seed 2/);
  await page.getByTestId('follow').selectOption('maddpg');
  await until(page, 'the followed run counted', () => Number(document.querySelector('[data-testid=episode-count]').textContent) >= 1, 10000);
  // Legends show the latest values when nothing is hovered.
  await page.waitForTimeout(800);
  const legend = await page.evaluate(() => [...document.querySelectorAll('[data-testid=chart-reward] .u-legend .u-value')].map((e) => e.textContent));
  assert.ok(legend.slice(1).some((v) => v !== '--' && v !== ''), JSON.stringify(legend));
  await page.getByTestId('pause').click();
  assert.deepEqual(problems, []);
  await close();
});

const BAD_LINKS = [
  ['?seed=-5', ['seed = -5 is not a whole number in [0, 4294967295]; using 1']],
  ['?k=NaN', ['k = NaN is not a number in [0, 1]; using 0.5']],
  ['?algo=dqn&exp=moon', ['algo = dqn is not one of maddpg-e, maddpg-icm, maddpg; using maddpg-e',
    'exp = moon is not one of fixed1, fixed2, random; using fixed1']],
  ['?phi=2&speed=warp&delta=', ['phi = 2 is not a number in [0, 1]; using 1', 'speed = warp is not one of fast, watch; using fast',
    'delta =  is not a number in [0, 1]; using 0.5']],
  ['?preset=huge&lambda=-1&colour=red', ['preset = huge is not one of browser, paper; using browser',
    'lambda = -1 is not a number in [0, 1]; using 0.001', 'colour is not a parameter of this page; ignored']],
];

test('bad links: the page works, and one notice names each dropped parameter and its range', async () => {
  for (const [query, wants] of BAD_LINKS) {
    const { page, problems, close } = await open(query);
    await until(page, `the notice for ${query}`, () => !document.querySelector('[data-testid=notice]').hidden, 10000);
    const notice = await page.getByTestId('notice').textContent();
    for (const w of wants) assert.ok(notice.includes(w), `${query}: ${notice}`);
    assert.doesNotMatch(notice, /line \d+ column/);
    assert.equal(await page.getByTestId('error').textContent(), '');
    assert.equal(await page.evaluate(() => document.querySelectorAll('#sliders input').length), 6);
    assert.doesNotMatch(await page.evaluate(() => location.search), /NaN|huge|dqn|moon|warp|colour|seed=-5/);
    await page.getByTestId('reset').click();
    await page.getByTestId('train').click();
    await until(page, `training after ${query}`, () => Number(document.querySelector('[data-testid=episode-count]').textContent) >= 2, 60000);
    await page.getByTestId('pause').click();
    assert.deepEqual(problems, [], query);
    await close();
  }
});

test('a paper-preset link opens without an error; the pretrained teams then say which preset they need', async () => {
  const { page, problems, close } = await open('?preset=paper');
  await page.waitForTimeout(1500);
  assert.equal(await page.getByTestId('error').textContent(), '');
  await page.getByTestId('pretrained').click();
  assert.match(await page.getByTestId('error').textContent(), /trained with the browser preset/);
  assert.deepEqual(problems, []);
  await close();
});

test('a phone-width page has no horizontal scroll', async () => {
  const { page, problems, close } = await open('', { width: 390, height: 844 });
  await page.waitForTimeout(1000);
  const { scroll, client } = await page.evaluate(() => ({ scroll: document.documentElement.scrollWidth, client: document.documentElement.clientWidth }));
  assert.ok(scroll <= client, `scrollWidth ${scroll} > clientWidth ${client}`);
  if (SHOTS) await page.screenshot({ path: path.join(SHOTS, 'first-visit-phone.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await close();
});

/** Eqs. 10-14 written out here, independently of the Rust module the page uses. */
function emotionByHand(episodes, { phi, delta, omega, k, rhoMin, rhoMax }) {
  let h = 0;
  return episodes.map(([kJoy, kFear, rSad]) => {
    const kSad = 3 - kJoy;
    const change = phi * kJoy * 10 + delta * kFear * -2 + omega * kSad * (kSad ? rSad : 0); // eq. 11
    const prev = h;
    h = prev + change; // eq. 10
    const e = h > prev ? 1 : 0; // eq. 12
    let rho = Math.abs(h) < 1e-6 ? 1 : prev / h;
    rho = Math.min(rhoMax, Math.max(rhoMin, rho));
    return { H: h, E: e, C: e === 1 ? k * Math.exp(rho) : rho }; // eq. 14
  });
}

test('the emotion sandbox gives eqs. 10-14 for a clicked sequence', async () => {
  const { page, problems, close } = await open();
  const clicks = ['sb-failure', 'sb-collision', 'sb-success', 'sb-success', 'sb-failure', 'sb-success'];
  for (const c of clicks) await page.getByTestId(c).click();
  await until(page, 'six sandbox rows', () => document.querySelectorAll('[data-testid=sb-row]').length === 6, 10000);
  const read = () => page.evaluate(() => [...document.querySelectorAll('[data-testid=sb-row]')].map((r) => ({
    H: Number(r.querySelector('[data-col=H]').textContent),
    E: Number(r.querySelector('[data-col=E]').textContent),
    C: Number(r.querySelector('[data-col=C]').textContent),
  })));
  const eps = { 'sb-success': [1, 0, -0.05], 'sb-failure': [0, 0, -0.05], 'sb-collision': [0, 1, -0.05] };
  const want = emotionByHand(clicks.map((c) => eps[c]), { phi: 1, delta: 0.5, omega: 0.5, k: 0.5, rhoMin: -1, rhoMax: 2 });
  const got = await read();
  got.forEach((g, m) => {
    assert.ok(Math.abs(g.H - want[m].H) < 1e-3, `H_${m + 1}: ${g.H} vs ${want[m].H}`);
    assert.equal(g.E, want[m].E, `E_${m + 1}`);
    assert.ok(Math.abs(g.C - want[m].C) < 1e-3, `C_${m + 1}: ${g.C} vs ${want[m].C}`);
  });
  // The success that lifts H across zero gives rho < 0, so C falls below k.
  assert.ok(want[1].H < 0 && want[2].H > 0 && got[2].C < 0.5);
  // From far below zero (two episodes of three collisions) it reaches the floor k e^-1.
  await page.getByTestId('sb-clear').click();
  await page.getByTestId('sb-kjoy').fill('0');
  await page.getByTestId('sb-kfear').fill('3');
  await page.getByTestId('sb-add').click();
  await page.getByTestId('sb-add').click();
  await page.getByTestId('sb-success').click();
  await until(page, 'three sandbox rows', () => document.querySelectorAll('[data-testid=sb-row]').length === 3, 10000);
  const deep = await read();
  assert.ok(deep[1].H < -6 && deep[2].H > 0, JSON.stringify(deep));
  assert.ok(Math.abs(deep[2].C - 0.5 * Math.exp(-1)) < 1e-3, `floor: ${deep[2].C}`);
  await page.getByTestId('sb-clear').click();
  for (const c of clicks) await page.getByTestId(c).click();
  await until(page, 'six sandbox rows again', () => document.querySelectorAll('[data-testid=sb-row]').length === 6, 10000);
  // Without the clamp the same sequence gives the unclamped rho.
  await page.getByTestId('sb-clamp').uncheck();
  const free = emotionByHand(clicks.map((c) => eps[c]), { phi: 1, delta: 0.5, omega: 0.5, k: 0.5, rhoMin: -100, rhoMax: 100 });
  await page.waitForTimeout(500);
  const got2 = await read();
  got2.forEach((g, m) => assert.ok(Math.abs(g.C - free[m].C) < 1e-3, `free C_${m + 1}: ${g.C} vs ${free[m].C}`));
  assert.deepEqual(problems, []);
  await close();
});

test('the shipped references are the ones gather wrote into results/', () => {
  for (const e of ['fixed1', 'fixed2', 'random']) {
    const shipped = fs.readFileSync(path.join(WWW, `public/reference/${e}.json`), 'utf8');
    const made = fs.readFileSync(path.join(WWW, `../results/page-${e}/reference.json`), 'utf8');
    assert.equal(shipped, made, e);
  }
});

test('the paper-scale panel draws each committed comparison, and says which are not run yet', async () => {
  const { page, problems, close } = await open();
  const exps = ['fixed1', 'fixed2', 'random'];
  const shipped = exps.filter((e) => fs.existsSync(path.join(WWW, `public/reference/paper-${e}.json`)));
  await until(page, 'the paper-scale panel', (n) => document.querySelectorAll('.paper figcaption').length === 3
    && !!window.__playground.paper && Object.keys(window.__playground.paper).length === n, 20000, shipped.length);
  const info = await page.evaluate(() => Object.fromEntries(['fixed1', 'fixed2', 'random'].map((e) => {
    const el = document.querySelector(`[data-testid=paper-${e}]`);
    const p = window.__playground.paper[e];
    return [e, {
      caption: el.parentElement.querySelector('figcaption').textContent,
      canvas: !!el.querySelector('canvas'),
      xmax: p ? p.scales.x.max : null,
      legend: p ? p.series.slice(1).map((s) => s.label).sort() : [],
    }];
  })));
  for (const e of exps) {
    if (shipped.includes(e)) {
      assert.ok(info[e].canvas, `${e}: a chart`);
      assert.ok(info[e].xmax >= 30000, `${e}: x spans 30,000 episodes (${info[e].xmax})`);
      assert.deepEqual(info[e].legend, ['maddpg', 'maddpg-e', 'maddpg-icm']);
      assert.match(info[e].caption, /mean ± 1 std over \d+ seeds/i);
    } else {
      assert.match(info[e].caption, /not run yet/);
    }
  }
  // Drawn: the canvas is not blank where a chart is.
  if (shipped.length) {
    const blank = await page.evaluate((e) => {
      const c = document.querySelector(`[data-testid=paper-${e}] canvas`);
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let colored = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && !(d[i] === d[i + 1] && d[i + 1] === d[i + 2])) colored += 1;
      return colored;
    }, shipped[0]);
    assert.ok(blank > 100, `coloured pixels of the curves: ${blank}`);
  }
  assert.deepEqual(problems, []);
  await close();
});

test('the naive and the encircling scripted teams replay in the arena', async () => {
  const { page, problems, close } = await open('?algo=maddpg-e&exp=random&preset=browser&seed=4&speed=fast');
  for (const [button, kind, label] of [['scripted-greedy', 'scripted-greedy', /naive team/], ['scripted-encircle', 'scripted-encircle', /encircling/]]) {
    await page.getByTestId(button).click();
    await until(page, kind, (k) => window.__playground.view.kind === k && window.__playground.view.n >= 2, 10000, kind);
    assert.match(await page.locator('#view-kind').textContent(), label);
  }
  assert.deepEqual(problems, []);
  await close();
});
