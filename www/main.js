// The page: controls, the arena animation, charts and the emotion explainer. Training happens
// in module workers (worker.js); every array layout comes from the Rust schema they send.
import { MSG, STEPS_PER_SECOND } from './protocol.js';
import { Arena } from './arena.js';
import { Charts, Run } from './charts.js';

const $ = (id) => document.getElementById(id);
const ALGOS = ['maddpg', 'maddpg-icm', 'maddpg-e'];
// Sliders: [url key, config path, label, min, max, step]
const SLIDERS = [
  ['phi', ['emotion', 'phi'], 'φ (joy weight)', 0, 1, 0.05],
  ['delta', ['emotion', 'delta'], 'δ (fear weight)', 0, 1, 0.05],
  ['omega', ['emotion', 'omega'], 'ω (sadness weight)', 0, 1, 0.05],
  ['k', ['emotion', 'k'], 'k (eq. 14)', 0, 1, 0.05],
  ['lambda', ['reward', 'lambda'], 'λ (crowding penalty)', 0, 1, 0.01],
  ['noise', ['train', 'noise_start'], 'exploration σ at start', 0, 1, 0.01],
];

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
};
window.__playground = state; // for the browser tests and the benchmark

// ---- URL: the whole configuration and seed, so that a link reproduces a run -------------
const params = new URLSearchParams(location.search);
function readUrl() {
  if (params.has('algo')) $('algorithm').value = params.get('algo');
  if (params.has('exp')) $('experiment').value = params.get('exp');
  if (params.has('preset')) $('preset').value = params.get('preset');
  if (params.has('seed')) $('seed').value = params.get('seed');
  if (params.has('speed')) $('speed').value = params.get('speed');
}
function writeUrl() {
  const p = new URLSearchParams();
  p.set('algo', $('algorithm').value);
  p.set('exp', $('experiment').value);
  p.set('preset', $('preset').value);
  p.set('seed', $('seed').value);
  p.set('speed', $('speed').value);
  for (const [key] of SLIDERS) {
    const el = $(`slider-${key}`);
    if (el) p.set(key, el.value);
    else if (params.has(key)) p.set(key, params.get(key));
  }
  history.replaceState(null, '', `${location.pathname}?${p}`);
}

function setPath(obj, path, value) {
  let o = obj;
  path.slice(0, -1).forEach((k) => (o = o[k] = o[k] || {}));
  o[path[path.length - 1]] = value;
}

/** The config fields this page sets over the preset. */
function overrides(algorithm = $('algorithm').value) {
  const seed = Number($('seed').value);
  const o = { train: { algorithm, seed }, task: { start: $('experiment').value } };
  for (const [key, path] of SLIDERS) {
    const el = $(`slider-${key}`);
    const v = el ? el.value : params.get(key);
    if (v != null && v !== '') setPath(o, path, Number(v));
  }
  return o;
}

function showError(msg) {
  $('error').textContent = msg;
}

function validSeed() {
  const v = $('seed').value;
  const n = Number(v);
  if (!/^\d+$/.test(v) || n > 4294967295) {
    showError(`seed = ${v} is outside [0, 4294967295] (a whole number)`);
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
}

/** The worker whose frames the arena shows: MADDPG-E in compare mode. */
function viewIndex() {
  return state.compare ? ALGOS.indexOf('maddpg-e') : 0;
}

function broadcast(msg) {
  state.workers.forEach((w) => w.postMessage(msg));
}

function onWorker(i, m) {
  switch (m.type) {
    case MSG.READY:
      if (!state.schema) init(m.schema);
      if (i === viewIndex()) state.config = m.config;
      state.runs[i] = new Run(state.runNames[i], m.schema.metrics.columns);
      if (state.runs.filter(Boolean).length === state.workers.length) {
        charts.setup(state.runs);
        buildSliders(state.config);
        renderPresets();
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
        renderExplainer(r.row(r.n - 1));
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
      renderPlayEmotion(m.terms);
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
    case MSG.ERROR:
      showError(m.message);
      break;
    default:
      break;
  }
}

const fmt = (x, d) => (Number.isFinite(x) ? x.toFixed(d) : '–');

// ---- arena animation --------------------------------------------------------------------------
let arena = null;
function showFrames(frames, kind) {
  const v = state.view;
  const len = state.schema.frame.len;
  if (kind === 'greedy') {
    v.kind = 'greedy';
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
  $('view-kind').textContent = { greedy: 'replaying a recent greedy episode', watch: 'watching training live', play: 'you are the target' }[kind];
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
  if (arena && v.kind === 'greedy' && v.n > 0) {
    const pos = (now - v.t0) / stepMs;
    const k = Math.floor(pos) % (v.n + 5); // hold the last frame half a second
    const a = Math.min(k, v.n - 1);
    const b = Math.min(k + 1, v.n - 1);
    arena.draw(v.frames.subarray(a * len, (a + 1) * len), v.frames.subarray(b * len, (b + 1) * len), pos % 1, now);
  } else if (arena && v.cur) {
    const u = Math.min(1, (now - v.tCur) / stepMs);
    arena.draw(v.prev || v.cur, v.cur, u, now);
  }
  if (state.dirty && now - (state.lastChart || 0) > 400) {
    charts.redraw();
    state.dirty = false;
    state.lastChart = now;
  }
  requestAnimationFrame(animate);
}

// ---- explainer ----------------------------------------------------------------------------------
function renderExplainer(row) {
  if (!row || !state.config) return;
  const e = state.config.emotion;
  const rJoy = state.config.reward.search_bonus;
  const rFear = state.config.reward.obstacle_penalty;
  const hPrev = row.H - row.H_change;
  const rho = Math.abs(row.H) < e.zero_eps ? 1 : hPrev / row.H;
  const rhoC = Math.min(e.rho_max, Math.max(e.rho_min, rho));
  const n = (x, d = 3) => (Number.isFinite(x) ? Number(x).toFixed(d) : String(x));
  $('ex-episode').textContent = String(row.episode);
  const c14 = row.E === 1
    ? `C = k·e<sup>ρ</sup> = ${n(e.k, 2)}·e<sup>${n(rhoC)}</sup> = <b>${n(row.C)}</b>`
    : `C = ρ = <b>${n(row.C)}</b>`;
  $('explainer').innerHTML = `
    <p>K<sub>joy</sub> = ${row.K_joy} found the target, K<sub>sad</sub> = ${row.K_sad} did not,
       K<sub>fear</sub> = ${row.K_fear} collided; r<sub>sad</sub> = ${n(row.r_sad, 4)}
       (the sad chasers' mean −0.1·d).</p>
    <p class="eq"><b>eq. 11</b> H<sup>change</sup> = φK<sub>joy</sub>r<sub>joy</sub> + δK<sub>fear</sub>r<sub>fear</sub> + ωK<sub>sad</sub>r<sub>sad</sub>
       = ${n(e.phi, 2)}·${row.K_joy}·${n(rJoy, 0)} + ${n(e.delta, 2)}·${row.K_fear}·(${n(rFear, 0)}) + ${n(e.omega, 2)}·${row.K_sad}·(${n(row.r_sad, 4)})
       = <b>${n(row.H_change)}</b></p>
    <p class="eq"><b>eq. 10</b> H<sub>m</sub> = H<sub>m−1</sub> + H<sup>change</sup> = ${n(hPrev)} + ${n(row.H_change)} = <b>${n(row.H)}</b></p>
    <p class="eq"><b>eq. 12</b> E = ${row.E} because H<sub>m</sub> ${row.E === 1 ? '&gt;' : '≤'} H<sub>m−1</sub></p>
    <p class="eq"><b>eq. 14</b> ρ = H<sub>m−1</sub>/H<sub>m</sub> = ${n(rho)}${rhoC !== rho ? `, clamped to ${n(rhoC)}` : ''}; ${c14}
       ${Number.isFinite(row.C_raw) && Math.abs(row.C_raw - row.C) > 1e-6 ? ` (unguarded: ${n(row.C_raw)})` : ''}</p>
    <p class="eq"><b>eq. 13</b> this episode's rewards r<sup>e</sup> were scaled by ${row.episode === 1 ? '1 (episode 1)' : 'C'}:
       intrinsic ${n(row.intrinsic_mean)} per step; return ${n(row.return_total, 2)} in all, ${n(row.return_ext, 2)} extrinsic.</p>
    <p>Score ${row.score}, search time ${n(row.search_time, 1)} s, ${row.collisions} chaser-steps in collision.</p>`;
}

function renderPlayEmotion(t) {
  const names = state.schema.emotion_terms;
  const v = Object.fromEntries(names.map((k, i) => [k, t[i]]));
  renderExplainer({
    episode: 'now (play)', K_joy: v.K_joy, K_sad: v.K_sad, K_fear: v.K_fear, r_sad: v.r_sad,
    H_change: v.H_change, H: v.H, E: v.E, C: v.C, C_raw: v.C, intrinsic_mean: NaN,
    return_total: NaN, return_ext: NaN, score: v.K_joy > 0 ? 5 : 0, search_time: NaN, collisions: '–',
  });
}

// ---- controls ---------------------------------------------------------------------------------
function buildSliders(cfg) {
  const box = $('sliders');
  box.innerHTML = '';
  for (const [key, path, label, min, max, step] of SLIDERS) {
    const value = path.reduce((o, k) => o[k], cfg);
    const id = `slider-${key}`;
    const wrap = document.createElement('label');
    wrap.innerHTML = `<span>${label}: <output id="${id}-out">${value}</output></span>
      <input id="${id}" data-testid="${id}" type="range" min="${min}" max="${max}" step="${step}" value="${value}">`;
    box.appendChild(wrap);
    const input = wrap.querySelector('input');
    input.addEventListener('input', () => ($(`${id}-out`).textContent = input.value));
    input.addEventListener('change', () => {
      const o = {};
      setPath(o, path, Number(input.value));
      broadcast({ type: MSG.APPLY, overrides: o });
      writeUrl();
    });
  }
}

function renderPresets() {
  const p = state.schema.presets;
  const rows = [
    ['episodes', (c) => c.train.episodes], ['batch size', (c) => c.train.batch_size],
    ['replay capacity', (c) => c.train.replay_capacity], ['update every (steps)', (c) => c.train.update_every],
    ['learning starts', (c) => c.train.learning_starts], ['actor lr', (c) => c.train.actor_lr],
    ['critic lr', (c) => c.train.critic_lr], ['γ', (c) => c.train.gamma], ['τ', (c) => c.train.tau],
    ['T (steps)', (c) => c.task.episode_len], ['search criterion', (c) => c.task.criterion],
  ];
  $('presets').innerHTML = `<tr><th></th><th>browser</th><th>paper</th></tr>${rows
    .map(([k, f]) => `<tr><td>${k}</td><td>${f(p.browser)}</td><td>${f(p.paper)}</td></tr>`)
    .join('')}`;
}

function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => {
    URL.revokeObjectURL(a.href);
    a.remove();
  }, 1000);
}

function exportCsv() {
  const m = state.schema.metrics;
  const lines = [m.columns.join(',')];
  for (const run of state.runs) {
    for (let i = 0; i < run.n; i++) {
      lines.push(m.columns.map((c) => {
        const v = run.data[c][i];
        if (c === 'algorithm') return m.algorithm_codes[v];
        if (c === 'experiment') return m.experiment_codes[v];
        return Number.isFinite(v) ? String(v) : 'NaN';
      }).join(','));
    }
  }
  download(new Blob([`${lines.join('\n')}\n`], { type: 'text/csv' }), `episodes-${$('experiment').value}-seed${$('seed').value}.csv`);
}

async function loadPretrained() {
  const name = `${$('algorithm').value}-fixed1.safetensors`;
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

const keys = new Set();
function steerFromKeys() {
  const dx = (keys.has('ArrowRight') ? 1 : 0) - (keys.has('ArrowLeft') ? 1 : 0);
  const dy = (keys.has('ArrowUp') ? 1 : 0) - (keys.has('ArrowDown') ? 1 : 0);
  state.workers[viewIndex()].postMessage({ type: MSG.STEER, dx, dy });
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
  $('reset').addEventListener('click', () => {
    if (!validSeed()) return;
    state.pendingStart = false;
    showError('');
    startRuns();
  });
  for (const id of ['algorithm', 'experiment', 'preset', 'seed']) {
    $(id).addEventListener('change', () => {
      if (!validSeed()) return;
      showError('');
      writeUrl();
      state.pendingStart = false;
      startRuns();
    });
  }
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
  $('export-csv').addEventListener('click', exportCsv);
  $('compare').addEventListener('click', () => {
    if (!validSeed()) return;
    state.compare = !state.compare;
    $('compare').setAttribute('aria-pressed', String(state.compare));
    $('algorithm').disabled = state.compare;
    state.pendingStart = false;
    startRuns();
  });
  $('pretrained').addEventListener('click', loadPretrained);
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
    const tx = v[len.header.length + 3 * len.entity_fields.length + len.entity_fields.indexOf('x')];
    const ty = v[len.header.length + 3 * len.entity_fields.length + len.entity_fields.indexOf('y')];
    state.workers[viewIndex()].postMessage({ type: MSG.STEER, dx: x - tx, dy: y - ty });
    e.preventDefault();
  };
  $('arena').addEventListener('touchstart', touch, { passive: false });
  $('arena').addEventListener('touchmove', touch, { passive: false });
  $('arena').addEventListener('touchend', () => state.workers[viewIndex()].postMessage({ type: MSG.STEER, dx: 0, dy: 0 }));
  window.addEventListener('resize', () => charts.resize());
}

let charts = null;
function init(schema) {
  state.schema = schema;
  arena = new Arena($('arena'), schema.frame);
}

charts = new Charts(
  { reward: $('chart-reward'), score: $('chart-score'), emotion: $('chart-emotion'), loss: $('chart-loss') },
  (episode) => {
    const r = state.runs[viewIndex()];
    if (r && episode >= 1 && episode <= r.n) renderExplainer(r.row(episode - 1));
  },
);
state.charts = charts;
readUrl();
wire();
startRuns();
if (!params.has('algo')) loadPretrained(); // competent chasers in the first second
requestAnimationFrame(animate);
