// Controls built from what the worker reports: the emotion and reward sliders, the presets
// table, and the downloads (model bytes, the metrics as CSV with the SPEC's columns).
import { SLIDERS, getPath } from './url.js';

/** One slider per SLIDERS entry at `cfg`'s value; `onChange(path, value)` after each change. */
export function buildSliders(box, cfg, onChange) {
  box.innerHTML = '';
  for (const [key, path, label, min, max, step] of SLIDERS) {
    const value = getPath(cfg, path);
    const id = `slider-${key}`;
    const wrap = document.createElement('label');
    wrap.innerHTML = `<span>${label}: <output id="${id}-out">${value}</output></span>
      <input id="${id}" data-testid="${id}" type="range" min="${min}" max="${max}" step="${step}" value="${value}">`;
    box.appendChild(wrap);
    const input = wrap.querySelector('input');
    const out = wrap.querySelector('output');
    input.addEventListener('input', () => (out.textContent = input.value));
    input.addEventListener('change', () => onChange(path, Number(input.value)));
  }
}

/** Both presets' values side by side. */
export function renderPresets(table, presets) {
  const rows = [
    ['episodes', (c) => c.train.episodes], ['batch size', (c) => c.train.batch_size],
    ['replay capacity', (c) => c.train.replay_capacity], ['update every (steps)', (c) => c.train.update_every],
    ['learning starts', (c) => c.train.learning_starts], ['actor lr', (c) => c.train.actor_lr],
    ['critic lr', (c) => c.train.critic_lr], ['γ', (c) => c.train.gamma], ['τ', (c) => c.train.tau],
    ['T (steps)', (c) => c.task.episode_len], ['search criterion', (c) => c.task.criterion],
    ['demonstrations (episodes, script)', (c) => `${c.train.demo_episodes}, ${c.train.demo_policy}`],
    ['imitation weights (cloning, DAgger)', (c) => `${c.train.demo_bc}, ${c.train.dagger}`],
    ['observation (frame, target, catcher flag)', (c) => `${c.task.obs_frame}, ${c.task.obs_target}, ${c.task.obs_catcher}`],
    ['chaser action', (c) => c.task.chaser_action],
    ['exploration σ (start → end, correlation)', (c) => `${c.train.noise_start} → ${c.train.noise_end}, ${c.train.noise_corr}`],
  ];
  table.innerHTML = `<tr><th></th><th>browser</th><th>paper</th></tr>${rows
    .map(([k, f]) => `<tr><td>${k}</td><td>${f(presets.browser)}</td><td>${f(presets.paper)}</td></tr>`)
    .join('')}`;
}

export function download(blob, name) {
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

/** Every run's rows as CSV, with `metrics.columns` (names for algorithm and experiment). */
export function csvText(metrics, runs, config) {
  const t = config && config.train;
  const taught = t && (t.demo_episodes > 0 || t.demo_bc > 0 || t.dagger > 0);
  // A run with the scripted teacher says so before the header (read with comment='#').
  const lines = taught ? [`# scripted teacher (not in the paper): ${JSON.stringify({
    demo_episodes: t.demo_episodes, demo_policy: t.demo_policy, demo_bc: t.demo_bc, dagger: t.dagger,
  })}`] : [];
  lines.push(metrics.columns.join(','));
  for (const run of runs) {
    for (let i = 0; i < run.n; i++) {
      lines.push(metrics.columns.map((c) => {
        const v = run.data[c][i];
        if (c === 'algorithm') return metrics.algorithm_codes[v];
        if (c === 'experiment') return metrics.experiment_codes[v];
        return Number.isFinite(v) ? String(v) : 'NaN';
      }).join(','));
    }
  }
  return `${lines.join('\n')}\n`;
}
