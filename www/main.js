// The page: controls, the arena animation, charts, the emotion panel and sandbox. Training
// happens in module workers (worker.js); every array layout comes from the Rust schema they
// send. One concern per module: url.js (the address and its checks), arena.js, charts.js,
// reference.js (the shipped curves), paper.js (the paper-scale results), explainer.js (eqs.
// 10-14 for one episode), sandbox.js, controls.js (sliders, the presets table, downloads).
import { MSG, STEPS_PER_SECOND } from './protocol.js';
import { Arena } from './arena.js';
import { Charts, Run } from './charts.js';
import {
  SLIDERS, SEED_MAX, checkParams, droppedNotice, getPath, setPath, writeUrl as replaceUrl,
} from './url.js';
import { loadReference, describe } from './reference.js';
import { showPaperScale } from './paper.js';
import { renderExplainer, playRow } from './explainer.js';
import { Sandbox } from './sandbox.js';
import { buildSliders, renderPresets, download, csvText } from './controls.js';

const $ = (id) => document.getElementById(id);
const ALGOS = ['maddpg', 'maddpg-icm', 'maddpg-e'];

const state = {
  schema: null,
  config: null,
  runs: [], // Run per worker
  workers: [],
  compare: false,
  playing: false,
  marks: [],
  view: { kind: 'none', frames: null, t0: 0, prev: null, cur: null, tCur: 0 },
  lastRow: null,
  rafIntervals: [],
  reference: null,
  paper: null, // the paper-scale charts by experiment (paper.js)
  dropped: [],
};
window.__playground = state; // for the browser tests and the benchmark

// ---- URL: checked once on arrival; bad values fall back to defaults, named in a notice ------
const arrival = checkParams(new URLSearchParams(location.search));
const urlSliders = arrival.ok.sliders; // slider values from the address, until sliders exist
state.dropped = arrival.dropped;
function applyUrl() {
  const o = arrival.ok;
  if (o.algo) $('algorithm').value = o.algo;
  if (o.exp) $('experiment').value = o.exp;
  if (o.chasers) $('chasers').value = o.chasers;
  fitStart();
  if (o.preset) $('preset').value = o.preset;
  if (o.seed) $('seed').value = o.seed;
  if (o.speed) $('speed').value = o.speed;
}
function writeUrl() {
  const v = {
    algo: $('algorithm').value, exp: $('experiment').value, preset: $('preset').value,
    seed: $('seed').value, speed: $('speed').value, chasers: $('chasers').value,
  };
  for (const [key] of SLIDERS) {
    const el = $(`slider-${key}`);
    v[key] = el ? el.value : urlSliders[key];
  }
  replaceUrl(v);
}


/**
 * Table 3's fixed starts place the paper's 3 chasers (the Rust config refuses other teams on
 * them): another team size moves the experiment to random starts, and says so.
 */
function fitStart() {
  const n = Number($('chasers').value);
  const fixed = $('experiment').value !== 'random';
  $('experiment').querySelectorAll('option').forEach((opt) => (opt.disabled = n !== 3 && opt.value !== 'random'));
  if (n !== 3 && fixed) {
    $('experiment').value = 'random';
    $('notice').textContent = `${n} chasers play on random starts: the fixed starts of the paper's Table 3 place 3.`;
    $('notice').hidden = false;
  }
}

/** The config fields this page sets over the preset. */
function overrides(algorithm = $('algorithm').value) {
  const seed = Number($('seed').value);
  const o = {
    train: { algorithm, seed },
    task: { start: $('experiment').value },
    world: { chasers: Number($('chasers').value) },
  };
  for (const [key, path] of SLIDERS) {
    const el = $(`slider-${key}`);
    const v = el ? el.value : urlSliders[key];
    if (v != null && v !== '') setPath(o, path, Number(v));
  }
  return o;
}

function showError(msg) {
  $('error').textContent = msg;
}

function validSeed() {
  const v = $('seed').value;
  if (!/^\d+$/.test(v) || Number(v) > SEED_MAX) {
    showError(`seed = ${v} is outside [0, ${SEED_MAX}] (a whole number)`);
    return false;
  }
  return true;
}

// ---- workers --------------------------------------------------------------------------------
function spawn(algorithm, index) {
  const w = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  w.onmessage = (e) => onWorker(index, e.data);
  w.onerror = (e) => showError(`worker failed: ${e.message}`);
  w.postMessage({ type: MSG.INIT, preset: $('preset').value, overrides: overrides(algorithm) });
  return w;
}

function startRuns() {
  state.workers.forEach((w) => w.terminate());
  const algos = state.compare ? ALGOS : [$('algorithm').value];
  state.runs = [];
  state.marks = [];
  state.workers = algos.map((a, i) => spawn(a, i));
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

/** The worker whose frames the arena shows: the followed one in compare mode. */
function viewIndex() {
  return state.compare ? ALGOS.indexOf($('follow').value) : 0;
}

function broadcast(msg) {
  state.workers.forEach((w) => w.postMessage(msg));
}

function onWorker(i, m) {
  switch (m.type) {
    case MSG.READY:
      // A new team size brings a new frame layout: the arena follows it.
      if (!state.schema || JSON.stringify(state.schema.frame) !== JSON.stringify(m.schema.frame)) init(m.schema);
      if (i === viewIndex()) {
        state.config = m.config;
        charts.demos = m.config.train.demo_episodes;
        noticeDropped();
      }
      state.runs[i] = new Run(state.runNames[i], m.schema.metrics.columns);
      if (state.runs.filter(Boolean).length === state.workers.length) {
        charts.setup(state.runs);
        charts.redraw();
        markFirstChart();
        buildSliders($('sliders'), state.config, onSlider);
        renderPresets($('presets'), state.schema.presets);
        sandbox.refresh();
      }
      state.workers[i].postMessage({ type: MSG.MODE, mode: $('speed').value });
      if (state.pendingStart) state.workers[i].postMessage({ type: MSG.START });
      if (state.pendingModel && i === viewIndex()) {
        state.workers[i].postMessage({ type: MSG.LOAD, bytes: state.pendingModel });
        state.pendingModel = null;
      }
      break;
    case MSG.ROWS:
      state.runs[i].push(m.rows);
      if (i === viewIndex()) {
        const r = state.runs[i];
        state.lastRow = r.n - 1;
        renderExplainer($('explainer'), $('ex-episode'), r.row(r.n - 1), state.config);
        const recent = r.data.score.slice(-100);
        $('success-rate').textContent = `${Math.round((100 * recent.filter((s) => s > 0).length) / recent.length)} %`;
      }
      state.dirty = true;
      break;
    case MSG.STATUS:
      if (i === viewIndex()) {
        $('episode-count').textContent = String(m.episodes);
        $('rates').textContent = `${fmt(m.stepsPerSec, 0)} steps/s, ${fmt(m.updatesPerSec, 1)} updates/s`;
        state.status = m;
      }
      break;
    case MSG.FRAMES:
      if (i === viewIndex()) showFrames(m.frames, m.kind);
      break;
    case MSG.EMOTION:
      renderExplainer($('explainer'), $('ex-episode'), playRow(m.terms, state.schema.emotion_terms), state.config);
      break;
    case MSG.SAVED:
      download(new Blob([m.bytes], { type: 'application/octet-stream' }),
        `${state.runNames[i]}-${$('experiment').value}-seed${$('seed').value}-ep${state.runs[i].n}.safetensors`);
      break;
    case MSG.LOADED:
      showError('');
      state.modelsLoaded = (state.modelsLoaded || 0) + 1;
      $('model-status').textContent = `· model loaded (${state.modelsLoaded})`;
      break;
    case MSG.APPLIED:
      if (i === viewIndex()) {
        state.marks.push(m.episode);
        charts.marks = state.marks;
      }
      break;
    case MSG.SANDBOXED:
      if (i === viewIndex()) sandbox.show(state.schema, m);
      break;
    case MSG.ERROR:
      showError(m.message);
      break;
    default:
      break;
  }
}

/** Once the preset's values are known: one notice naming every parameter the URL lost. */
function noticeDropped() {
  if (!state.dropped.length) return;
  const text = droppedNotice(state.dropped, (s) => getPath(state.config, s[1]));
  $('notice').textContent = `This link had values the page cannot use: ${text}.`;
  $('notice').hidden = false;
  state.dropped = [];
  writeUrl();
}

const fmt = (x, d) => (Number.isFinite(x) ? x.toFixed(d) : '–');

// ---- arena animation --------------------------------------------------------------------------
let arena = null;
function showFrames(frames, kind) {
  const v = state.view;
  const len = state.schema.frame.len;
  if (kind === 'greedy' || kind.startsWith('scripted-')) {
    v.kind = kind;
    v.frames = frames;
    v.n = frames.length / len;
    v.t0 = performance.now();
  } else {
    if (v.kind !== kind) v.prev = null;
    v.kind = kind;
    v.prev = v.cur || frames;
    v.cur = frames;
    v.tCur = performance.now();
  }
  $('view-kind').textContent = {
    greedy: 'replaying a recent greedy episode',
    watch: 'watching training live',
    play: 'you are the target',
    'scripted-greedy': 'a naive team: every chaser straight at the target (no learning)',
    'scripted-encircle': 'a scripted encircling team (no learning)',
  }[kind];
}

/** The greedy replay's step counter: "step 12 of 29, caught" (or "not caught in 50"). */
function stepLabel(frames, k, n) {
  const f = state.schema.frame;
  const step = frames[k * f.len + f.header.indexOf('step')];
  const last = frames[(n - 1) * f.len + f.header.indexOf('searched_mask')];
  const end = last > 0 ? `caught at step ${n - 1}` : `not caught in ${n - 1} steps`;
  return `step ${step} of ${n - 1}, ${end}`;
}

let lastRaf = 0;
function animate(now) {
  if (lastRaf) {
    state.rafIntervals.push(now - lastRaf);
    if (state.rafIntervals.length > 2000) state.rafIntervals.shift();
  }
  lastRaf = now;
  const v = state.view;
  const len = state.schema ? state.schema.frame.len : 0;
  const stepMs = 1000 / STEPS_PER_SECOND;
  if (arena && v.frames && v.n > 0 && (v.kind === 'greedy' || v.kind.startsWith('scripted-'))) {
    const pos = (now - v.t0) / stepMs;
    const k = Math.floor(pos) % (v.n + 5); // hold the last frame half a second
    const a = Math.min(k, v.n - 1);
    const b = Math.min(k + 1, v.n - 1);
    arena.draw(v.frames.subarray(a * len, (a + 1) * len), v.frames.subarray(b * len, (b + 1) * len), pos % 1, now);
    $('step-count').textContent = stepLabel(v.frames, a, v.n);
  } else if (arena && v.cur) {
    const u = Math.min(1, (now - v.tCur) / stepMs);
    arena.draw(v.prev || v.cur, v.cur, u, now);
    $('step-count').textContent = '';
  }
  if (state.dirty && now - (state.lastChart || 0) > 400) {
    charts.redraw();
    state.dirty = false;
    state.lastChart = now;
  }
  requestAnimationFrame(animate);
}

// ---- controls ---------------------------------------------------------------------------------
function onSlider(path, value) {
  const o = {};
  setPath(o, path, value);
  broadcast({ type: MSG.APPLY, overrides: o });
  writeUrl();
  sandbox.refresh();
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
    const w = state.workers[viewIndex()];
    if (state.runs[viewIndex()]) w.postMessage({ type: MSG.LOAD, bytes }, [bytes]);
    else state.pendingModel = bytes;
  } catch (e) {
    showError(String(e.message || e));
  }
}

/** Load time to the first chart drawn with the reference (make bench-browser reports it). */
function markFirstChart() {
  if (!state.firstChartMs && state.reference && charts.plots.reward) state.firstChartMs = performance.now();
}

async function showReference() {
  state.reference = await loadReference($('experiment').value);
  charts.setReference(state.reference);
  charts.redraw();
  markFirstChart();
  const sentence = describe(state.reference);
  document.querySelectorAll('.chart-ref').forEach((el) => {
    el.textContent = sentence;
    el.title = state.reference ? state.reference.source : '';
  });
}

/** The sandbox's numbers come from the followed worker, with the current emotion weights. */
function sandboxCompute(inputs, clamp) {
  const w = state.workers[viewIndex()];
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

const keys = new Set();
function steerFromKeys() {
  const dx = (keys.has('ArrowRight') ? 1 : 0) - (keys.has('ArrowLeft') ? 1 : 0);
  const dy = (keys.has('ArrowUp') ? 1 : 0) - (keys.has('ArrowDown') ? 1 : 0);
  state.workers[viewIndex()].postMessage({ type: MSG.STEER, dx, dy });
}

function restart() {
  if (!validSeed()) return false;
  showError('');
  writeUrl();
  state.pendingStart = false;
  startRuns();
  return true;
}

function wire() {
  $('train').addEventListener('click', () => {
    showError('');
    state.pendingStart = true;
    broadcast({ type: MSG.START });
  });
  $('pause').addEventListener('click', () => {
    state.pendingStart = false;
    broadcast({ type: MSG.PAUSE });
  });
  $('reset').addEventListener('click', restart);
  for (const id of ['algorithm', 'preset', 'seed']) $(id).addEventListener('change', restart);
  $('experiment').addEventListener('change', () => {
    if (restart()) showReference();
  });
  $('chasers').addEventListener('change', () => {
    const exp = $('experiment').value;
    fitStart();
    if (restart() && exp !== $('experiment').value) showReference();
  });
  $('speed').addEventListener('change', () => {
    broadcast({ type: MSG.MODE, mode: $('speed').value });
    writeUrl();
  });
  $('save-model').addEventListener('click', () => state.workers[viewIndex()].postMessage({ type: MSG.SAVE }));
  $('load-model').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (!file) return;
    const bytes = await file.arrayBuffer();
    state.workers[viewIndex()].postMessage({ type: MSG.LOAD, bytes }, [bytes]);
    e.target.value = '';
  });
  $('export-csv').addEventListener('click', () => download(
    new Blob([csvText(state.schema.metrics, state.runs)], { type: 'text/csv' }),
    `episodes-${$('experiment').value}-seed${$('seed').value}.csv`,
  ));
  $('compare').addEventListener('click', () => {
    if (!validSeed()) return;
    state.compare = !state.compare;
    $('compare').setAttribute('aria-pressed', String(state.compare));
    $('algorithm').disabled = state.compare;
    // Compare starts at once: the three runs train as soon as their workers are up.
    state.pendingStart = state.compare;
    startRuns();
  });
  $('follow').addEventListener('change', () => {
    state.view = { kind: 'none', frames: null, t0: 0, prev: null, cur: null, tCur: 0 };
    const r = state.runs[viewIndex()];
    if (r && r.n) renderExplainer($('explainer'), $('ex-episode'), r.row(r.n - 1), state.config);
  });
  $('pretrained').addEventListener('click', loadPretrained);
  for (const policy of ['greedy', 'encircle']) {
    $(`scripted-${policy}`).addEventListener('click', () => {
      // Replays wait for training to pause, so that the next greedy replay does not cover them.
      state.pendingStart = false;
      broadcast({ type: MSG.PAUSE });
      state.workers[viewIndex()].postMessage({ type: MSG.SCRIPTED, policy });
    });
  }
  $('play').addEventListener('click', () => {
    state.playing = !state.playing;
    $('play').setAttribute('aria-pressed', String(state.playing));
    $('play-hint').hidden = !state.playing;
    state.workers[viewIndex()].postMessage({ type: MSG.PLAY, on: state.playing, seed: Number($('seed').value) });
  });
  window.addEventListener('keydown', (e) => {
    if (!state.playing || !e.key.startsWith('Arrow')) return;
    e.preventDefault();
    keys.add(e.key);
    steerFromKeys();
  });
  window.addEventListener('keyup', (e) => {
    if (!state.playing || !e.key.startsWith('Arrow')) return;
    keys.delete(e.key);
    steerFromKeys();
  });
  const touch = (e) => {
    if (!state.playing) return;
    const r = $('arena').getBoundingClientRect();
    const t = e.touches ? e.touches[0] : e;
    if (!t) return;
    const x = ((t.clientX - r.left) / r.width) * 2 - 1;
    const y = 1 - ((t.clientY - r.top) / r.height) * 2;
    const v = state.view.cur;
    const len = state.schema.frame;
    if (!v) return;
    const at = len.header.length + state.schema.world.target * len.entity_fields.length;
    const tx = v[at + len.entity_fields.indexOf('x')];
    const ty = v[at + len.entity_fields.indexOf('y')];
    state.workers[viewIndex()].postMessage({ type: MSG.STEER, dx: x - tx, dy: y - ty });
    e.preventDefault();
  };
  $('arena').addEventListener('touchstart', touch, { passive: false });
  $('arena').addEventListener('touchmove', touch, { passive: false });
  $('arena').addEventListener('touchend', () => state.workers[viewIndex()].postMessage({ type: MSG.STEER, dx: 0, dy: 0 }));
  window.addEventListener('resize', () => {
    charts.resize();
    for (const p of Object.values(state.paper || {})) p.setSize({ width: Math.max(260, p.root.parentElement.clientWidth || 400), height: p.height });
  });
}

let charts = null;
function init(schema) {
  state.schema = schema;
  arena = new Arena($('arena'), schema.frame);
  // Frames of the old layout are not drawn with the new one.
  Object.assign(state.view, { frames: null, n: 0, cur: null, prev: null });
}

charts = new Charts(
  { reward: $('chart-reward'), score: $('chart-score'), emotion: $('chart-emotion'), loss: $('chart-loss') },
  (episode) => {
    const r = state.runs[viewIndex()];
    if (r && episode >= 1 && episode <= r.n) renderExplainer($('explainer'), $('ex-episode'), r.row(episode - 1), state.config);
  },
);
state.charts = charts;
const sandbox = new Sandbox($('sandbox'), sandboxCompute);
state.sandbox = sandbox;
applyUrl();
wire();
startRuns();
showReference();
showPaperScale($('paper-charts')).then((p) => { state.paper = p; });
// Competent chasers in the first second, unless the link names an algorithm (a run from
// scratch) or another preset.
if (!arrival.ok.algo && $('preset').value === 'browser') loadPretrained();
requestAnimationFrame(animate);
