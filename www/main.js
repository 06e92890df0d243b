// The page: it makes the one state object, wires the controls and boots. Training happens in
// module workers (runs.js, worker.js); every array layout comes from the Rust schema they send.
// One concern per module, each handed the state: form.js (the controls and the address; url.js
// checks a link), runs.js (the workers), messages.js (what their messages do), view.js (the
// arena's animation), steer.js (play mode's input), charts.js, reference.js (the shipped
// curves), paper.js (the paper-scale results), map.js (where the emotion reward helps), explainer.js (eqs. 10-14 for one episode),
// sandbox.js, controls.js (sliders, the presets table, downloads).
import { MSG } from './protocol.js';
import { Charts } from './charts.js';
import { SLIDERS, checkParams, setPath } from './url.js';
import { loadReference, describe, referenceName } from './reference.js';
import { showMap } from './map.js';
import { showPaperScale } from './paper.js';
import { renderExplainer } from './explainer.js';
import { Sandbox } from './sandbox.js';
import { download, csvText } from './controls.js';
import { $, applyUrl, fitStart, showError, showTeacher, validSeed, writeUrl } from './form.js';
import { broadcast, startRuns, viewIndex, viewed } from './runs.js';
import { messageHandler } from './messages.js';
import { startAnimation } from './view.js';
import { wireSteering } from './steer.js';

// ---- the state: everything the page knows, in one object passed to every module ------------
const arrival = checkParams(new URLSearchParams(location.search));
const state = {
  schema: null,
  config: null,
  runs: [], // Run per worker
  workers: [],
  runNames: [],
  compare: false,
  playing: false,
  marks: [],
  view: { kind: 'none', frames: null, t0: 0, prev: null, cur: null, tCur: 0 },
  arena: null,
  charts: null,
  sandbox: null,
  lastRow: null,
  rafIntervals: [],
  reference: null,
  paper: null, // the paper-scale charts by experiment (paper.js)
  map: null, // the map's index once drawn (map.js)
  dropped: arrival.dropped, // what the link had that the page cannot use, named once
  urlSliders: arrival.ok.sliders, // slider values from the address, until sliders exist
};
window.__playground = state; // for the browser tests and the benchmark

/** Load time to the first chart drawn with the reference (make bench-browser reports it). */
function markFirstChart() {
  if (!state.firstChartMs && state.reference && state.charts.plots.reward) state.firstChartMs = performance.now();
}

function onSlider(path, value) {
  const o = {};
  setPath(o, path, value);
  broadcast(state, { type: MSG.APPLY, overrides: o });
  writeUrl(state.urlSliders);
  state.sandbox.refresh();
}

const onMessage = messageHandler({ onSlider, markFirstChart });

function restart() {
  if (!validSeed()) return false;
  showError('');
  writeUrl(state.urlSliders);
  state.pendingStart = false;
  startRuns(state, onMessage);
  return true;
}

async function loadPretrained() {
  // The shipped teams were trained with the browser preset; another preset's observation
  // layout would refuse them.
  if ($('preset').value !== 'browser') {
    showError('The pretrained teams are trained with the browser preset: choose it to watch them.');
    return;
  }
  const algo = state.compare ? $('follow').value : $('algorithm').value;
  const name = `${algo}-fixed1.safetensors`;
  try {
    const res = await fetch(`./models/${name}`);
    if (!res.ok) throw new Error(`no pretrained model ${name} (${res.status})`);
    const bytes = await res.arrayBuffer();
    if (state.runs[viewIndex(state)]) viewed(state).postMessage({ type: MSG.LOAD, bytes }, [bytes]);
    else state.pendingModel = bytes;
  } catch (e) {
    showError(String(e.message || e));
  }
}

async function showReference() {
  state.reference = await loadReference(referenceName($('experiment').value, $('target').value, $('reward').value));
  state.charts.setReference(state.reference);
  state.charts.redraw();
  markFirstChart();
  const sentence = describe(state.reference);
  document.querySelectorAll('.chart-ref').forEach((el) => {
    el.textContent = sentence;
    el.title = state.reference ? state.reference.source : '';
  });
}

/** The sandbox's numbers come from the followed worker, with the current emotion weights. */
function sandboxCompute(inputs, clamp) {
  const w = viewed(state);
  if (!w || !state.config) return;
  const cfg = JSON.parse(JSON.stringify(state.config));
  for (const [key, path] of SLIDERS) {
    const el = $(`slider-${key}`);
    if (el) setPath(cfg, path, Number(el.value));
  }
  if (!clamp) {
    // The widest clamp the config allows: rho is left as eq. 14 has it.
    cfg.emotion.rho_min = -100;
    cfg.emotion.rho_max = 100;
  }
  w.postMessage({ type: MSG.SANDBOX, config: JSON.stringify(cfg), inputs });
}

// ---- the controls ------------------------------------------------------------------------------
function wireRunControls() {
  $('train').addEventListener('click', () => {
    showError('');
    state.pendingStart = true;
    broadcast(state, { type: MSG.START });
  });
  $('pause').addEventListener('click', () => {
    state.pendingStart = false;
    broadcast(state, { type: MSG.PAUSE });
  });
  $('reset').addEventListener('click', restart);
  for (const id of ['algorithm', 'preset', 'seed']) $(id).addEventListener('change', restart);
  $('teacher').addEventListener('change', () => {
    showTeacher();
    restart();
  });
  for (const id of ['experiment', 'target', 'reward']) {
    $(id).addEventListener('change', () => {
      if (restart()) showReference();
    });
  }
  $('chasers').addEventListener('change', () => {
    const exp = $('experiment').value;
    fitStart();
    if (restart() && exp !== $('experiment').value) showReference();
  });
  $('speed').addEventListener('change', () => {
    broadcast(state, { type: MSG.MODE, mode: $('speed').value });
    writeUrl(state.urlSliders);
  });
  $('compare').addEventListener('click', () => {
    if (!validSeed()) return;
    state.compare = !state.compare;
    $('compare').setAttribute('aria-pressed', String(state.compare));
    $('algorithm').disabled = state.compare;
    // Compare starts at once: the three runs train as soon as their workers are up.
    state.pendingStart = state.compare;
    startRuns(state, onMessage);
  });
  $('follow').addEventListener('change', () => {
    state.view = { kind: 'none', frames: null, t0: 0, prev: null, cur: null, tCur: 0 };
    const r = state.runs[viewIndex(state)];
    if (r && r.n) renderExplainer($('explainer'), $('ex-episode'), r.row(r.n - 1), state.config);
  });
}

function wireFilesAndViews() {
  $('save-model').addEventListener('click', () => viewed(state).postMessage({ type: MSG.SAVE }));
  $('load-model').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (!file) return;
    const bytes = await file.arrayBuffer();
    viewed(state).postMessage({ type: MSG.LOAD, bytes }, [bytes]);
    e.target.value = '';
  });
  $('export-csv').addEventListener('click', () => download(
    new Blob([csvText(state.schema.metrics, state.runs, state.config)], { type: 'text/csv' }),
    `episodes-${$('experiment').value}-seed${$('seed').value}.csv`,
  ));
  $('pretrained').addEventListener('click', loadPretrained);
  for (const policy of ['greedy', 'encircle']) {
    $(`scripted-${policy}`).addEventListener('click', () => {
      // Replays wait for training to pause, so that the next greedy replay does not cover them.
      state.pendingStart = false;
      broadcast(state, { type: MSG.PAUSE });
      viewed(state).postMessage({ type: MSG.SCRIPTED, policy });
    });
  }
  $('play').addEventListener('click', () => {
    state.playing = !state.playing;
    $('play').setAttribute('aria-pressed', String(state.playing));
    $('play-hint').hidden = !state.playing;
    viewed(state).postMessage({ type: MSG.PLAY, on: state.playing, seed: Number($('seed').value) });
  });
  wireSteering(state);
  window.addEventListener('resize', () => {
    state.charts.resize();
    for (const p of Object.values(state.paper || {})) p.setSize({ width: Math.max(260, p.root.parentElement.clientWidth || 400), height: p.height });
  });
}

// ---- boot ---------------------------------------------------------------------------------------
state.charts = new Charts(
  { reward: $('chart-reward'), score: $('chart-score'), emotion: $('chart-emotion'), loss: $('chart-loss') },
  (episode) => {
    const r = state.runs[viewIndex(state)];
    if (r && episode >= 1 && episode <= r.n) renderExplainer($('explainer'), $('ex-episode'), r.row(episode - 1), state.config);
  },
);
state.sandbox = new Sandbox($('sandbox'), sandboxCompute);
applyUrl(arrival.ok);
wireRunControls();
wireFilesAndViews();
startRuns(state, onMessage);
showReference();
showPaperScale($('paper-charts')).then((p) => { state.paper = p; });
// A click on a map cell sets the controls to its task and loads its curves.
showMap($('map'), ({ target, reward, start }) => {
  $('target').value = target;
  $('reward').value = reward;
  $('experiment').value = start;
  fitStart();
  if (restart()) showReference();
}).then((m) => {
  state.map = m;
  state.mapMs = performance.now(); // make bench-first-chart reports it beside the first chart
});
// Competent chasers in the first second, unless the link names an algorithm (a run from
// scratch) or another preset.
if (!arrival.ok.algo && $('preset').value === 'browser') loadPretrained();
startAnimation(state);
