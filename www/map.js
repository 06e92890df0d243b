// "Where does the emotion reward help?": issue 30's map, from `map/index.json` (`maddpg-e map`
// writes it from the gathered results/map-* cells; `make reference` copies it here). One table
// per start, a row per target and a column per reward; each cell shows P(MADDPG-E > MADDPG) on
// the index's metric with its 95 % interval, coloured by whether the interval excludes 1/2, and
// the same against the control (MADDPG with r_e counted twice). A click hands the cell's task
// to `onPick`, which sets the controls and loads the cell's curves (`map/CELL.json`).

const TARGET_NAMES = { static: 'at rest', random: 'random walk', evade: 'evading' };
const REWARD_NAMES = { dense: 'eq. 5 (dense)', sparse: 'sparse (r1-r4)' };
const START_NAMES = { fixed1: 'fixed start 1', random: 'random starts' };

const fmt = (v) => (Number.isFinite(v) ? v.toFixed(2) : '–');

/** 'up' where an interval [p, lo, hi] lies above 1/2, 'down' below, '' where it holds 1/2. */
export function side(p) {
  if (!Array.isArray(p)) return '';
  if (p[1] > 0.5) return 'up';
  if (p[2] < 0.5) return 'down';
  return '';
}

function cellButton(cell, metric, onPick) {
  const b = document.createElement('button');
  b.type = 'button';
  b.className = 'map-cell';
  b.dataset.testid = `map-cell-${cell.cell}`;
  const vsMaddpg = cell.p_e_over?.maddpg?.[metric];
  const vsControl = cell.p_e_over?.['maddpg-2re']?.[metric];
  const s = side(vsMaddpg);
  if (s) b.classList.add(`map-${s}`);
  const runs = cell.arms?.['maddpg-e']?.runs ?? 0;
  b.innerHTML = vsMaddpg
    ? `<strong>${fmt(vsMaddpg[0])}</strong> <small>[${fmt(vsMaddpg[1])}, ${fmt(vsMaddpg[2])}]</small>`
      + `<br><small>vs 2 r_e: ${vsControl ? `${fmt(vsControl[0])} [${fmt(vsControl[1])}, ${fmt(vsControl[2])}]` : '–'}</small>`
    : '<small>no pair yet</small>';
  b.title = `${TARGET_NAMES[cell.target]} target, ${REWARD_NAMES[cell.reward]}, ${START_NAMES[cell.start]}: `
    + `${runs} MADDPG-E runs; click to load its curves and set the controls`;
  b.addEventListener('click', () => onPick({ target: cell.target, reward: cell.reward, start: cell.start }));
  return b;
}

/** Draws the map into `root`; resolves to the index, or null when none ships with the page. */
export async function showMap(root, onPick) {
  let index = null;
  try {
    const res = await fetch('./map/index.json');
    if (res.ok) index = await res.json();
  } catch {
    index = null;
  }
  if (!index || !Array.isArray(index.cells)) {
    root.textContent = 'The map has not been run yet (make map, then make reference).';
    return null;
  }
  const byName = Object.fromEntries(index.cells.map((c) => [c.cell, c]));
  for (const start of index.starts) {
    const table = document.createElement('table');
    table.className = 'map-table';
    const cap = table.createCaption();
    cap.textContent = START_NAMES[start] || start;
    const head = table.createTHead().insertRow();
    head.insertCell().textContent = 'target \\ reward';
    for (const r of index.rewards) head.insertCell().textContent = REWARD_NAMES[r] || r;
    const body = table.createTBody();
    for (const t of index.targets) {
      const row = body.insertRow();
      row.insertCell().textContent = TARGET_NAMES[t] || t;
      for (const r of index.rewards) {
        const td = row.insertCell();
        const cell = byName[`${t}-${r}-${start}`];
        if (cell) td.append(cellButton(cell, index.metric, onPick));
        else td.textContent = 'not run yet';
      }
    }
    root.append(table);
  }
  return index;
}
