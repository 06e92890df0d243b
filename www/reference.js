// The shipped reference curves: a comparison's means per 100 episodes with their spread over
// seeds (`maddpg-e compare --gather` writes reference.json; `make reference` copies it here),
// so that the charts show what MADDPG, MADDPG-ICM and MADDPG-E give before anything is trained.

/**
 * The reference file of the controls' task: `reference/E.json` for the calibrated task (the
 * evading target, eq. 5's reward), else the map's cell `map/TARGET-REWARD-E.json` (map.js).
 */
export function referenceName(experiment, target = 'evade', reward = 'dense') {
  return target === 'evade' && reward === 'dense' ? `reference/${experiment}` : `map/${target}-${reward}-${experiment}`;
}

/** The reference `name` (`reference/fixed1`, `paper-random`...), or null when none ships with the page. */
export async function loadReference(name) {
  const path = name.includes('/') ? name : `reference/${name}`;
  try {
    const res = await fetch(`./${path}.json`);
    if (!res.ok) return null;
    return await res.json();
  } catch {
    return null;
  }
}

/** One sentence on what the reference is; the command that made it goes in a tooltip. */
export function describe(ref) {
  if (!ref) return 'No reference run ships for this task yet: the charts show your run only.';
  const a = Object.values(ref.algorithms)[0];
  // A reference made with the opt-in teacher (`compare --teacher`) says so.
  const taught = / --teacher\b/.test(ref.source) ? ', trained with the scripted teacher (not in the paper)' : '';
  return `Lighter, dashed: reference runs (MADDPG-E green, MADDPG-ICM red, MADDPG blue)${taught}, `
    + `mean ± 1 std over ${a.seeds} seeds per algorithm, per ${ref.block} episodes.`;
}
