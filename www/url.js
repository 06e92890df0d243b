// URL state: algorithm, experiment, target, reward, preset, seed, speed, the teacher and the slider values live in the
// address, so that a link reproduces a run. Every parameter is checked on arrival: a value that
// is not allowed is replaced by its default, the page works, and one notice names each dropped
// parameter and what it allows. No visitor ever sees a JSON position.

/** Sliders: [url key, config path, label, min, max, step]. */
export const SLIDERS = [
  ['phi', ['emotion', 'phi'], 'φ (joy weight)', 0, 1, 0.05],
  ['delta', ['emotion', 'delta'], 'δ (fear weight)', 0, 1, 0.05],
  ['omega', ['emotion', 'omega'], 'ω (sadness weight)', 0, 1, 0.05],
  ['k', ['emotion', 'k'], 'k (eq. 14)', 0, 1, 0.05],
  ['lambda', ['reward', 'lambda'], 'λ (crowding penalty)', 0, 1, 0.01],
  ['noise', ['train', 'noise_start'], 'exploration σ at start', 0, 1, 0.01],
];

export const SEED_MAX = 4294967295;

/** The value at a config path (`['emotion', 'k']`), undefined where it is missing. */
export const getPath = (obj, path) => path.reduce((o, k) => (o == null ? o : o[k]), obj);

/** Sets the value at a config path, making the objects on the way. */
export function setPath(obj, path, value) {
  let o = obj;
  path.slice(0, -1).forEach((k) => (o = o[k] = o[k] || {}));
  o[path[path.length - 1]] = value;
}

/** URL keys of the select controls: each allows the values of its <select> in the page. */
const SELECTS = {
  algo: 'algorithm', exp: 'experiment', preset: 'preset', speed: 'speed', chasers: 'chasers', target: 'target', reward: 'reward',
};

const TEXT_MAX = 40; // a value longer than this is shortened in the notice

function shown(v) {
  return v.length > TEXT_MAX ? `${v.slice(0, TEXT_MAX)}…` : v;
}

/**
 * Checks `params` (URLSearchParams) against the page's controls. Returns the accepted values
 * and the dropped ones, each `{ key, value, allowed }`; the default is filled in by the caller,
 * which knows it (the select's first option, the preset's slider value).
 */
export function checkParams(params, doc = document) {
  const ok = { sliders: {} };
  const dropped = [];
  for (const [key, value] of params) {
    if (SELECTS[key]) {
      const options = [...doc.getElementById(SELECTS[key]).options].map((o) => o.value);
      if (options.includes(value)) ok[key] = value;
      else dropped.push({ key, value, allowed: `one of ${options.join(', ')}`, fallback: options[0] });
    } else if (key === 'teacher') {
      if (value === '0' || value === '1') ok.teacher = value === '1';
      else dropped.push({ key, value, allowed: 'one of 0, 1', fallback: '0' });
    } else if (key === 'seed') {
      if (/^\d+$/.test(value) && Number(value) <= SEED_MAX) ok.seed = value;
      else dropped.push({ key, value, allowed: `a whole number in [0, ${SEED_MAX}]`, fallback: '1' });
    } else {
      const s = SLIDERS.find(([k]) => k === key);
      if (!s) {
        dropped.push({ key, value, allowed: 'not a parameter of this page' });
        continue;
      }
      const [, , , min, max] = s;
      const x = value.trim() === '' ? NaN : Number(value);
      if (Number.isFinite(x) && x >= min && x <= max) ok.sliders[key] = x;
      else dropped.push({ key, value, allowed: `a number in [${min}, ${max}]`, slider: s });
    }
  }
  return { ok, dropped };
}

/** One sentence per dropped parameter: `k = NaN is not a number in [0, 1]; using 0.5`. */
export function droppedNotice(dropped, sliderDefault) {
  return dropped.map((d) => {
    const fallback = d.slider ? sliderDefault(d.slider) : d.fallback;
    const verb = d.allowed.startsWith('not a parameter') ? `${d.key} is ${d.allowed}; ignored`
      : `${d.key} = ${shown(d.value)} is not ${d.allowed}; using ${fallback}`;
    return verb;
  }).join('. ');
}

/** The address for the current controls (replaces the current one, no new history entry). */
export function writeUrl(values) {
  const p = new URLSearchParams();
  for (const [k, v] of Object.entries(values)) if (v != null && v !== '') p.set(k, String(v));
  history.replaceState(null, '', `${location.pathname}?${p}`);
}
