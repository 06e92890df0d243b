// The arena's animation: greedy and scripted replays (looped, with the step counter), the
// training episode and play mode (interpolated between the two latest frames at the display's
// frame rate), and the charts' redraw at most every 400 ms. The page's state is passed in.
import { STEPS_PER_SECOND } from './protocol.js';
import { Arena } from './arena.js';
import { $ } from './form.js';

const KINDS = {
  greedy: 'replaying a recent greedy episode',
  watch: 'watching training live',
  play: 'you are the target',
  'scripted-greedy': 'a naive team: every chaser straight at the target (no learning)',
  'scripted-encircle': 'a scripted encircling team (no learning)',
};

const replayed = (kind) => kind === 'greedy' || kind.startsWith('scripted-');

/** A (new) frame layout from the worker's schema: a new arena; old frames are not drawn. */
export function initArena(state, schema) {
  state.schema = schema;
  state.arena = new Arena($('arena'), schema.frame);
  Object.assign(state.view, { frames: null, n: 0, cur: null, prev: null });
}

export function showFrames(state, frames, kind) {
  const v = state.view;
  if (replayed(kind)) {
    v.kind = kind;
    v.frames = frames;
    v.n = frames.length / state.schema.frame.len;
    v.t0 = performance.now();
  } else {
    if (v.kind !== kind) v.prev = null;
    v.kind = kind;
    v.prev = v.cur || frames;
    v.cur = frames;
    v.tCur = performance.now();
  }
  $('view-kind').textContent = KINDS[kind];
}

/** The greedy replay's step counter: "step 12 of 29, caught" (or "not caught in 50"). */
function stepLabel(state, frames, k, n) {
  const f = state.schema.frame;
  const step = frames[k * f.len + f.header.indexOf('step')];
  const last = frames[(n - 1) * f.len + f.header.indexOf('searched_mask')];
  const end = last > 0 ? `caught at step ${n - 1}` : `not caught in ${n - 1} steps`;
  return `step ${step} of ${n - 1}, ${end}`;
}

/** Starts the requestAnimationFrame loop (its intervals are kept for the benchmark). */
export function startAnimation(state) {
  let lastRaf = 0;
  const frame = (now) => {
    if (lastRaf) {
      state.rafIntervals.push(now - lastRaf);
      if (state.rafIntervals.length > 2000) state.rafIntervals.shift();
    }
    lastRaf = now;
    const { view: v, arena } = state;
    const len = state.schema ? state.schema.frame.len : 0;
    const stepMs = 1000 / STEPS_PER_SECOND;
    if (arena && v.frames && v.n > 0 && replayed(v.kind)) {
      const pos = (now - v.t0) / stepMs;
      const k = Math.floor(pos) % (v.n + 5); // hold the last frame half a second
      const a = Math.min(k, v.n - 1);
      const b = Math.min(k + 1, v.n - 1);
      arena.draw(v.frames.subarray(a * len, (a + 1) * len), v.frames.subarray(b * len, (b + 1) * len), pos % 1, now);
      $('step-count').textContent = stepLabel(state, v.frames, a, v.n);
    } else if (arena && v.cur) {
      const u = Math.min(1, (now - v.tCur) / stepMs);
      arena.draw(v.prev || v.cur, v.cur, u, now);
      $('step-count').textContent = '';
    }
    if (state.dirty && now - (state.lastChart || 0) > 400) {
      state.charts.redraw();
      state.dirty = false;
      state.lastChart = now;
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}
