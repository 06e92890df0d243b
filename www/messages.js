// What the page does with each worker message (protocol.js names them): the schema and config
// when a worker is ready, metric rows, status, frames, saved and loaded models, the sandbox's
// numbers and errors. The page's state is passed in, with two hooks of the page's own:
// `onSlider` (a slider moved) and `markFirstChart` (the first chart with the reference).
import { MSG } from './protocol.js';
import { $, showError, writeUrl } from './form.js';
import { droppedNotice, getPath } from './url.js';
import { renderExplainer, playRow } from './explainer.js';
import { buildSliders, renderPresets, download } from './controls.js';
import { Run } from './charts.js';
import { viewIndex } from './runs.js';
import { initArena, showFrames } from './view.js';

const fmt = (x, d) => (Number.isFinite(x) ? x.toFixed(d) : '–');

/** Once the preset's values are known: one notice naming every parameter the URL lost. */
function noticeDropped(state) {
  if (!state.dropped.length) return;
  const text = droppedNotice(state.dropped, (s) => getPath(state.config, s[1]));
  $('notice').textContent = `This link had values the page cannot use: ${text}.`;
  $('notice').hidden = false;
  state.dropped = [];
  writeUrl(state.urlSliders);
}

function onReady(state, i, m, hooks) {
  const { charts } = state;
  // A new team size brings a new frame layout: the arena follows it.
  if (!state.schema || JSON.stringify(state.schema.frame) !== JSON.stringify(m.schema.frame)) initArena(state, m.schema);
  if (i === viewIndex(state)) {
    state.config = m.config;
    charts.demos = m.config.train.demo_episodes;
    noticeDropped(state);
  }
  state.runs[i] = new Run(state.runNames[i], m.schema.metrics.columns);
  if (state.runs.filter(Boolean).length === state.workers.length) {
    charts.setup(state.runs);
    charts.redraw();
    hooks.markFirstChart();
    buildSliders($('sliders'), state.config, hooks.onSlider);
    renderPresets($('presets'), state.schema.presets);
    state.sandbox.refresh();
  }
  state.workers[i].postMessage({ type: MSG.MODE, mode: $('speed').value });
  if (state.pendingStart) state.workers[i].postMessage({ type: MSG.START });
  if (state.pendingModel && i === viewIndex(state)) {
    state.workers[i].postMessage({ type: MSG.LOAD, bytes: state.pendingModel });
    state.pendingModel = null;
  }
}

function onRows(state, i, m) {
  state.runs[i].push(m.rows);
  if (i === viewIndex(state)) {
    const r = state.runs[i];
    state.lastRow = r.n - 1;
    renderExplainer($('explainer'), $('ex-episode'), r.row(r.n - 1), state.config);
    const recent = r.data.score.slice(-100);
    $('success-rate').textContent = `${Math.round((100 * recent.filter((s) => s > 0).length) / recent.length)} %`;
  }
  state.dirty = true;
}

/** The handler the runs' workers report to. */
export function messageHandler(hooks) {
  return (state, i, m) => {
    const viewed = i === viewIndex(state);
    switch (m.type) {
      case MSG.READY:
        onReady(state, i, m, hooks);
        break;
      case MSG.ROWS:
        onRows(state, i, m);
        break;
      case MSG.STATUS:
        if (viewed) {
          $('episode-count').textContent = String(m.episodes);
          $('rates').textContent = `${fmt(m.stepsPerSec, 0)} steps/s, ${fmt(m.updatesPerSec, 1)} updates/s`;
          state.status = m;
        }
        break;
      case MSG.FRAMES:
        if (viewed) showFrames(state, m.frames, m.kind);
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
        if (viewed) {
          state.marks.push(m.episode);
          state.charts.marks = state.marks;
        }
        break;
      case MSG.SANDBOXED:
        if (viewed) state.sandbox.show(state.schema, m);
        break;
      case MSG.ERROR:
        showError(m.message);
        break;
      default:
        break;
    }
  };
}
