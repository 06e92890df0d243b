// Issue 30's map panel in a real Chromium: it draws every cell the shipped index holds; a click
// on a cell sets the target, reward and start controls to its task, restarts the run on it and
// loads the cell's own curves into the charts; the two new controls come and go through the
// address like the others, and a bad value is named and dropped.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { until, WWW } from './harness.mjs';
import { session } from './session.mjs';

const { open } = session();
const INDEX = path.join(WWW, 'public/map/index.json');

const task = (page) => page.evaluate(() => {
  const c = window.__playground.config;
  return { target: c.task.target, start: c.task.start, distance: c.reward.distance_coef };
});

test('the map draws the shipped cells, and a click trains that cell with its curves', async (t) => {
  if (!fs.existsSync(INDEX)) {
    t.skip('no map ships yet (make map, make reference)');
    return;
  }
  const index = JSON.parse(fs.readFileSync(INDEX, 'utf8'));
  const { page, problems, close } = await open('?algo=maddpg-e&exp=fixed1&preset=browser&seed=4');
  await until(page, 'the map', () => window.__playground.map !== null && window.__playground.mapMs);
  assert.equal(await page.locator('.map-cell').count(), index.cells.length);
  // The cell furthest from the page's default task (the last one, sparse where it ships).
  const cell = index.cells.find((c) => c.reward === 'sparse' && c.target !== 'evade') || index.cells[index.cells.length - 1];
  await page.getByTestId(`map-cell-${cell.cell}`).click();
  await until(page, 'the cell\'s run', (want) => {
    const c = window.__playground.config;
    return c && c.task.target === want.target && c.task.start === want.start;
  }, 60000, cell);
  assert.equal(await page.getByTestId('target').inputValue(), cell.target);
  assert.equal(await page.getByTestId('reward').inputValue(), cell.reward);
  assert.equal(await page.getByTestId('experiment').inputValue(), cell.start);
  assert.deepEqual(await task(page), {
    target: cell.target, start: cell.start, distance: cell.reward === 'sparse' ? 0 : 0.1,
  });
  // The charts' reference is the cell's own file.
  await until(page, 'the cell\'s curves', (name) => window.__playground.reference
    && fetch(`./map/${name}.json`).then((r) => r.json())
      .then((j) => JSON.stringify(j) === JSON.stringify(window.__playground.reference)), 60000, cell.cell);
  if (cell.target !== 'evade') assert.match(page.url(), new RegExp(`target=${cell.target}`));
  if (cell.reward === 'sparse') assert.match(page.url(), /reward=sparse/);
  assert.deepEqual(problems, []);
  await close();
});

test('target and reward come from a link, and a bad one is named and dropped', async () => {
  let { page, problems, close } = await open('?algo=maddpg&exp=random&target=static&reward=sparse&seed=2');
  await until(page, 'the run', () => window.__playground.config !== null);
  assert.deepEqual(await task(page), { target: 'static', start: 'random', distance: 0 });
  assert.equal(await page.getByTestId('target').inputValue(), 'static');
  assert.deepEqual(problems, []);
  await close();
  ({ page, problems, close } = await open('?algo=maddpg&target=wall&reward=dense'));
  await until(page, 'the run', () => window.__playground.config !== null);
  assert.match(await page.getByTestId('notice').textContent(), /target = wall is not one of evade, static, random; using evade/);
  assert.deepEqual(await task(page), { target: 'evade', start: 'fixed1', distance: 0.1 });
  // The default task writes no key: links from before these controls read the same.
  assert.doesNotMatch(page.url(), /target=|reward=/);
  assert.deepEqual(problems, []);
  await close();
});
