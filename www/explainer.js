// The emotion panel: one episode written into eqs. 10-14 with its own numbers.
const n = (x, d = 3) => (Number.isFinite(x) ? Number(x).toFixed(d) : String(x));

/** Writes metric row `row` (column name -> value) into `el`, with the weights of `config`. */
export function renderExplainer(el, episodeEl, row, config) {
  if (!row || !config) return;
  const e = config.emotion;
  const rJoy = config.reward.search_bonus;
  const rFear = config.reward.obstacle_penalty;
  const hPrev = row.H - row.H_change;
  const rho = Math.abs(row.H) < e.zero_eps ? 1 : hPrev / row.H;
  const rhoC = Math.min(e.rho_max, Math.max(e.rho_min, rho));
  episodeEl.textContent = String(row.episode);
  const c14 = row.E === 1
    ? `C = k·e<sup>ρ</sup> = ${n(e.k, 2)}·e<sup>${n(rhoC)}</sup> = <b>${n(row.C)}</b>`
    : `C = ρ = <b>${n(row.C)}</b>`;
  el.innerHTML = `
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

/** Play mode: the running episode as if it ended now (`schema.emotion_terms` order). */
export function playRow(terms, names) {
  const v = Object.fromEntries(names.map((k, i) => [k, terms[i]]));
  return {
    episode: 'now (play)', K_joy: v.K_joy, K_sad: v.K_sad, K_fear: v.K_fear, r_sad: v.r_sad,
    H_change: v.H_change, H: v.H, E: v.E, C: v.C, C_raw: v.C, intrinsic_mean: NaN,
    return_total: NaN, return_ext: NaN, score: v.K_joy > 0 ? 5 : 0, search_time: NaN, collisions: '–',
  };
}
