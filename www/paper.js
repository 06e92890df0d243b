// The paper's scale at first sight: the committed comparisons of results/paper-E (`paper`
// preset, 30,000 episodes, report seeds; `make reference` copies their reference.json to
// public/reference/paper-E.json), drawn as success-rate curves with their spread, so that a
// visitor sees what MADDPG, MADDPG-ICM and MADDPG-E give at Table 2's budget without training.
import { loadReference } from './reference.js';
import { referenceChart } from './charts.js';

export const PAPER_EXPERIMENTS = [
  ['fixed1', 'fixed start 1 (Table 4)'],
  ['fixed2', 'fixed start 2 (Table 4)'],
  ['random', 'random starts (Table 5)'],
];

/** Draws one chart per experiment into `root`; returns the uPlot handles by experiment. */
export async function showPaperScale(root) {
  const plots = {};
  for (const [exp, label] of PAPER_EXPERIMENTS) {
    const fig = document.createElement('figure');
    const el = document.createElement('div');
    el.className = 'chart';
    el.dataset.testid = `paper-${exp}`;
    const cap = document.createElement('figcaption');
    fig.append(el, cap);
    root.append(fig);
    const ref = await loadReference(`paper-${exp}`);
    if (!ref) {
      cap.textContent = `${label}: not run yet (make results).`;
      continue;
    }
    plots[exp] = referenceChart(el, ref, 'score', 20, `Success rate (%), ${label}`);
    const a = Object.values(ref.algorithms)[0];
    cap.textContent = `Mean ± 1 std over ${a.seeds} seeds per algorithm, per ${ref.block} episodes.`;
    cap.title = ref.source;
  }
  return plots;
}
