// The runs and their module workers: one worker per run (three in compare mode), each owning
// one Rust `Playground`; commands go in (protocol.js), status, rows and frames come out and are
// handed to `onMessage(state, index, message)`. The page's state is passed in.
import { MSG } from './protocol.js';
import { $, overrides, showError } from './form.js';

export const ALGOS = ['maddpg', 'maddpg-icm', 'maddpg-e'];

/** The worker whose frames the arena shows: the followed one in compare mode. */
export function viewIndex(state) {
  return state.compare ? ALGOS.indexOf($('follow').value) : 0;
}

/** The followed run's worker. */
export function viewed(state) {
  return state.workers[viewIndex(state)];
}

export function broadcast(state, msg) {
  state.workers.forEach((w) => w.postMessage(msg));
}

function spawn(state, algorithm, index, onMessage) {
  const w = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  w.onmessage = (e) => onMessage(state, index, e.data);
  w.onerror = (e) => showError(`worker failed: ${e.message}`);
  w.postMessage({
    type: MSG.INIT, preset: $('preset').value, overrides: overrides(state.urlSliders, algorithm),
    teacher: $('teacher').checked,
  });
  return w;
}

/** Ends the running workers and starts the runs the controls ask for. */
export function startRuns(state, onMessage) {
  state.workers.forEach((w) => w.terminate());
  const algos = state.compare ? ALGOS : [$('algorithm').value];
  state.runs = [];
  state.marks = [];
  state.workers = algos.map((a, i) => spawn(state, a, i, onMessage));
  state.runNames = algos;
  state.lastRow = null;
  $('episode-count').textContent = '0';
  $('success-rate').textContent = '–';
  $('follow-wrap').hidden = !state.compare;
  $('compare-note').hidden = !state.compare;
  if (state.compare) {
    $('compare-note').textContent = `Training MADDPG, MADDPG-ICM and MADDPG-E side by side on seed ${$('seed').value}, `
      + 'one worker each; Pause stops all three, and the arena follows the run you pick.';
  }
}
