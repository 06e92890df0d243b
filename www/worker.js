// The training worker: owns one Playground (Rust, behind one handle), trains in chunks of a
// few milliseconds and yields between them, so that commands take effect at once.
import init, { Playground, schema, emotion_sequence } from '../pkg/maddpg_e.js';
import { MSG, STEPS_PER_SECOND } from './protocol.js';

const CHUNK_MS = 6; // work per chunk before yielding
const GREEDY_EVERY_MS = 2500; // fast mode: a fresh greedy episode to replay this often

let pg = null;
let running = false;
let mode = 'fast';
let playing = false;
let steer = { dx: 0, dy: 0 };
let loopToken = 0;
let greedySeed = 1;
const rate = { t: performance.now(), steps: 0, updates: 0, stepsPerSec: 0, updatesPerSec: 0 };

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const post = (type, body = {}, transfer = []) => postMessage({ type, ...body }, transfer);
const fail = (e) => post(MSG.ERROR, { message: String(e && e.message ? e.message : e) });

function status() {
  const now = performance.now();
  if (now - rate.t > 500) {
    const secs = (now - rate.t) / 1000;
    rate.stepsPerSec = (pg.total_steps() - rate.steps) / secs;
    rate.updatesPerSec = (pg.updates() - rate.updates) / secs;
    rate.t = now;
    rate.steps = pg.total_steps();
    rate.updates = pg.updates();
  }
  post(MSG.STATUS, {
    episodes: pg.episodes_done(), steps: pg.total_steps(), updates: pg.updates(),
    stepsPerSec: rate.stepsPerSec, updatesPerSec: rate.updatesPerSec,
    running, finished: pg.finished(), playing,
  });
}

function flushRows() {
  const rows = pg.take_rows();
  if (rows.length) post(MSG.ROWS, { rows }, [rows.buffer]);
}

function postGreedy() {
  const frames = pg.greedy_episode(greedySeed++);
  post(MSG.FRAMES, { frames, kind: 'greedy' }, [frames.buffer]);
}

async function loop(token) {
  let lastGreedy = 0;
  while (token === loopToken && (running || playing)) {
    try {
      if (playing) {
        const frames = pg.play_step(steer.dx, steer.dy);
        post(MSG.FRAMES, { frames, kind: 'play' }, [frames.buffer]);
        post(MSG.EMOTION, { terms: Array.from(pg.play_emotion()) });
        await sleep(1000 / STEPS_PER_SECOND);
        continue;
      }
      if (mode === 'watch') {
        pg.run(1);
        const frames = pg.frame();
        post(MSG.FRAMES, { frames, kind: 'watch' }, [frames.buffer]);
        flushRows();
        status();
        await sleep(1000 / STEPS_PER_SECOND);
      } else {
        const t0 = performance.now();
        do {
          pg.run(5);
        } while (performance.now() - t0 < CHUNK_MS && !pg.finished());
        flushRows();
        status();
        if (performance.now() - lastGreedy > GREEDY_EVERY_MS) {
          postGreedy();
          lastGreedy = performance.now();
        }
        await sleep(0); // yield: let START/PAUSE/APPLY in
      }
      if (pg.finished()) {
        running = false;
        flushRows();
        status();
      }
    } catch (e) {
      running = false;
      playing = false;
      fail(e);
      status();
    }
  }
}

function restart() {
  loopToken += 1;
  if (running || playing) loop(loopToken);
}

/** `b` over `a`, object by object (the page's overrides over the teacher's patch). */
function merged(a, b) {
  const out = { ...a };
  for (const [k, v] of Object.entries(b || {})) {
    out[k] = v && typeof v === 'object' && !Array.isArray(v) && a[k] ? merged(a[k], v) : v;
  }
  return out;
}

function build(preset, overrides, teacher) {
  // The opt-in scripted teacher is the Rust schema's patch (config::teacher_patch), under the
  // page's own overrides.
  const all = teacher ? merged(JSON.parse(schema()).teacher, overrides) : overrides;
  const next = new Playground(preset, JSON.stringify(all || {}));
  if (pg) pg.free();
  pg = next;
  rate.steps = 0;
  rate.updates = 0;
  // This run's layouts: its frames hold `world.chasers` chasers (schema() is the paper's world).
  post(MSG.READY, { schema: JSON.parse(pg.schema_json()), config: JSON.parse(pg.config_json()) });
  status();
  postGreedy();
}

const ready = init();

onmessage = async (e) => {
  const m = e.data;
  await ready;
  try {
    switch (m.type) {
      case MSG.INIT:
      case MSG.RESET:
        running = false;
        playing = false;
        loopToken += 1;
        build(m.preset, m.overrides, m.teacher);
        break;
      case MSG.START:
        if (!pg.finished()) running = true;
        playing = false;
        restart();
        break;
      case MSG.PAUSE:
        running = false;
        restart();
        status();
        break;
      case MSG.APPLY:
        post(MSG.APPLIED, { episode: pg.apply(JSON.stringify(m.overrides)) });
        break;
      case MSG.MODE:
        mode = m.mode;
        break;
      case MSG.SAVE: {
        const bytes = pg.save_model();
        post(MSG.SAVED, { bytes }, [bytes.buffer]);
        break;
      }
      case MSG.LOAD:
        pg.load_model(new Uint8Array(m.bytes));
        post(MSG.LOADED);
        postGreedy();
        break;
      case MSG.PLAY:
        playing = !!m.on;
        if (playing) pg.play_start(m.seed || 1);
        restart();
        status();
        break;
      case MSG.STEER:
        steer = { dx: m.dx, dy: m.dy };
        break;
      case MSG.SCRIPTED: {
        // A scripted team's episode to replay: what chasers do without learning.
        const frames = pg.scripted_episode(m.policy, greedySeed++);
        post(MSG.FRAMES, { frames, kind: `scripted-${m.policy}` }, [frames.buffer]);
        break;
      }
      case MSG.SANDBOX:
        // The same Rust emotion module as training, on the page's hand-made sequence.
        try {
          post(MSG.SANDBOXED, { outputs: Array.from(emotion_sequence(m.config, new Float64Array(m.inputs))) });
        } catch (err) {
          post(MSG.SANDBOXED, { error: String(err && err.message ? err.message : err) });
        }
        break;
      default:
        fail(`unknown message ${m.type}`);
    }
  } catch (err) {
    fail(err);
  }
};
