// The page's own controls and the address: the values a link brings are put into the controls
// once (url.js has checked them), every change is written back, and the config fields the page
// sets over the preset are read from the controls here. Nothing here is global: the caller
// passes the slider values a link brought until the sliders exist.
import { SLIDERS, SEED_MAX, setPath, writeUrl as replaceUrl } from './url.js';

export const $ = (id) => document.getElementById(id);

export function showError(msg) {
  $('error').textContent = msg;
}

/**
 * Table 3's fixed starts place the paper's 3 chasers (the Rust config refuses other teams on
 * them): another team size moves the experiment to random starts, and says so.
 */
export function fitStart() {
  const n = Number($('chasers').value);
  const fixed = $('experiment').value !== 'random';
  $('experiment').querySelectorAll('option').forEach((opt) => (opt.disabled = n !== 3 && opt.value !== 'random'));
  if (n !== 3 && fixed) {
    $('experiment').value = 'random';
    $('notice').textContent = `${n} chasers play on random starts: the fixed starts of the paper's Table 3 place 3.`;
    $('notice').hidden = false;
  }
}

/** The checked values of a link (`checkParams(...).ok`) into the controls. */
export function applyUrl(o) {
  if (o.algo) $('algorithm').value = o.algo;
  if (o.exp) $('experiment').value = o.exp;
  if (o.target) $('target').value = o.target;
  if (o.reward) $('reward').value = o.reward;
  if (o.chasers) $('chasers').value = o.chasers;
  fitStart();
  if (o.preset) $('preset').value = o.preset;
  if (o.seed) $('seed').value = o.seed;
  if (o.speed) $('speed').value = o.speed;
  if (o.teacher) $('teacher').checked = true;
  showTeacher();
}

/** The introduction says when the run learns from the scripted teacher. */
export function showTeacher() {
  $('teacher-note').hidden = !$('teacher').checked;
}

/** A slider's value: the slider's once it exists, else the link's. */
function sliderValue(key, urlSliders) {
  const el = $(`slider-${key}`);
  return el ? el.value : urlSliders[key];
}

/** The controls back into the address. */
export function writeUrl(urlSliders) {
  const v = {
    algo: $('algorithm').value, exp: $('experiment').value, preset: $('preset').value,
    // The calibrated task is the default: no key (a link from before these controls reads the same).
    target: $('target').value === 'evade' ? null : $('target').value,
    reward: $('reward').value === 'dense' ? null : $('reward').value,
    seed: $('seed').value, speed: $('speed').value, chasers: $('chasers').value,
    teacher: $('teacher').checked ? '1' : null, // off is the default: no key
  };
  for (const [key] of SLIDERS) v[key] = sliderValue(key, urlSliders);
  replaceUrl(v);
}

/** The config fields this page sets over the preset. */
export function overrides(urlSliders, algorithm = $('algorithm').value) {
  const seed = Number($('seed').value);
  const o = {
    train: { algorithm, seed },
    task: { start: $('experiment').value, target: $('target').value },
    world: { chasers: Number($('chasers').value) },
  };
  // The sparse reward is eq. 5 without its distance term: only r1-r4 (reward.distance_coef = 0).
  if ($('reward').value === 'sparse') o.reward = { distance_coef: 0 };
  for (const [key, path] of SLIDERS) {
    const v = sliderValue(key, urlSliders);
    if (v != null && v !== '') setPath(o, path, Number(v));
  }
  return o;
}

/** The seed box holds a whole number in range; otherwise the error line says why. */
export function validSeed() {
  const v = $('seed').value;
  if (!/^\d+$/.test(v) || Number(v) > SEED_MAX) {
    showError(`seed = ${v} is outside [0, ${SEED_MAX}] (a whole number)`);
    return false;
  }
  return true;
}
