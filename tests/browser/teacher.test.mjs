// The scripted teacher is one labelled opt-in, in a real Chromium: off on arrival (the run
// trains on the rewards alone), on by a click and by a link, and wherever it is on the
// introduction, the charts' shading and the exported CSV say so.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { until } from './harness.mjs';
import { session } from './session.mjs';

const s = session();
const open = (query) => s.open(query, { downloads: true });

const taught = (page) => page.evaluate(() => {
  const t = window.__playground.config.train;
  return { demos: t.demo_episodes, dagger: t.dagger, bc: t.demo_bc, policy: t.demo_policy };
});

test('the teacher is off on arrival and on by a click, and the introduction says so', async () => {
  const { page, problems, close } = await open('?algo=maddpg&exp=fixed1&preset=browser&seed=3');
  assert.equal(await page.getByTestId('teacher').isChecked(), false);
  assert.equal(await page.getByTestId('teacher-note').isVisible(), false);
  assert.deepEqual(await taught(page), { demos: 0, dagger: 0, bc: 0, policy: 'encircle' });
  assert.equal(await page.evaluate(() => window.__playground.charts.demos), 0, 'nothing shaded');
  await page.getByTestId('teacher').check();
  await until(page, 'the taught run', () => window.__playground.config.train.demo_episodes === 500);
  assert.deepEqual(await taught(page), { demos: 500, dagger: 100, bc: 10, policy: 'wait' });
  assert.equal(await page.getByTestId('teacher-note').isVisible(), true);
  assert.match(await page.getByTestId('teacher-note').textContent(), /not in the paper/);
  assert.equal(await page.evaluate(() => window.__playground.charts.demos), 500, 'the demonstrations are shaded');
  assert.match(page.url(), /teacher=1/);
  // Off again: the run trains on the rewards alone, and the link forgets the teacher.
  await page.getByTestId('teacher').uncheck();
  await until(page, 'the untaught run', () => window.__playground.config.train.demo_episodes === 0);
  assert.doesNotMatch(page.url(), /teacher=/);
  assert.deepEqual(problems, []);
  await close();
});

test('a link turns the teacher on, and the exported CSV names it before its header', async () => {
  const { page, problems, close } = await open('?algo=maddpg-e&exp=fixed1&preset=browser&seed=2&teacher=1');
  assert.equal(await page.getByTestId('teacher').isChecked(), true);
  assert.equal(await page.getByTestId('teacher-note').isVisible(), true);
  assert.deepEqual(await taught(page), { demos: 500, dagger: 100, bc: 10, policy: 'wait' });
  await page.getByTestId('train').click();
  await until(page, 'rows', () => window.__playground.runs[0] && window.__playground.runs[0].n >= 2);
  await page.getByTestId('pause').click();
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-csv').click()]);
  const lines = fs.readFileSync(await download.path(), 'utf8').split('\n');
  assert.match(lines[0], /^# scripted teacher \(not in the paper\): \{"demo_episodes":500,"demo_policy":"wait"/);
  assert.match(lines[1], /^episode,algorithm,experiment,seed,/);
  assert.deepEqual(problems, []);
  await close();
});

test('a bad teacher value in a link is named and dropped, and the teacher stays off', async () => {
  const { page, problems, close } = await open('?teacher=yes');
  assert.equal(await page.getByTestId('teacher').isChecked(), false);
  assert.match(await page.getByTestId('notice').textContent(), /teacher = yes is not one of 0, 1; using 0/);
  assert.equal((await taught(page)).demos, 0);
  assert.deepEqual(problems, []);
  await close();
});
