// The emotion sandbox: the visitor builds a short sequence of episodes by hand (who found the
// target, who collided, how far the others stayed) and watches H, E and C evolve under the
// current phi, delta, omega, k and rho's clamp. The numbers come from the Rust emotion module
// that training uses (through the worker's SANDBOX message), so the two cannot disagree.

const PRESETS = {
  // One chaser finds the target; the two others end the episode 0.5 away on average.
  success: { K_joy: 1, K_fear: 0, dist: 0.5 },
  failure: { K_joy: 0, K_fear: 0, dist: 0.5 },
  collision: { K_joy: 0, K_fear: 1, dist: 0.5 },
};
const MAX_EPISODES = 40;
const fmt = (x, d = 3) => (Number.isFinite(x) ? x.toFixed(d) : '–');

export class Sandbox {
  /** `compute(inputs, clamp)` asks the worker; its answer comes back through `show`. */
  constructor(root, compute) {
    this.root = root;
    this.compute = compute;
    this.episodes = [];
    this.schema = null;
    const q = (id) => root.querySelector(`[data-testid=${id}]`);
    for (const [name, ep] of Object.entries(PRESETS)) {
      q(`sb-${name}`).addEventListener('click', () => this.add(ep));
    }
    q('sb-add').addEventListener('click', () => this.add({
      K_joy: Number(q('sb-kjoy').value), K_fear: Number(q('sb-kfear').value), dist: Number(q('sb-dist').value),
    }));
    q('sb-clear').addEventListener('click', () => {
      this.episodes = [];
      this.refresh();
    });
    q('sb-clamp').addEventListener('change', () => this.refresh());
    for (const id of ['sb-kjoy', 'sb-kfear', 'sb-dist']) {
      q(id).addEventListener('input', () => (q(`${id}-out`).textContent = q(id).value));
    }
    this.q = q;
  }

  add(ep) {
    if (this.episodes.length >= MAX_EPISODES) this.episodes.shift();
    this.episodes.push(ep);
    this.refresh();
  }

  /** The inputs in `schema.sandbox.inputs` order: K_joy, K_fear, r_sad = -0.1 * distance. */
  inputs() {
    return this.episodes.flatMap((e) => [e.K_joy, e.K_fear, -0.1 * e.dist]);
  }

  refresh() {
    this.compute(this.inputs(), this.q('sb-clamp').checked);
  }

  /** The worker's answer: `outputs` (schema.sandbox.outputs per episode) or `error`. */
  show(schema, answer) {
    const table = this.q('sb-table');
    if (answer.error) {
      this.q('sb-error').textContent = answer.error;
      return;
    }
    this.q('sb-error').textContent = '';
    const names = schema.sandbox.outputs;
    const w = names.length;
    const rows = [];
    for (let m = 0; m < this.episodes.length; m++) {
      const o = Object.fromEntries(names.map((k, i) => [k, answer.outputs[m * w + i]]));
      const e = this.episodes[m];
      rows.push(`<tr data-testid="sb-row"><td>${m + 1}</td><td>${e.K_joy}</td><td>${o.K_sad}</td><td>${e.K_fear}</td>
        <td>${fmt(-0.1 * e.dist, 3)}</td><td>${fmt(o.H_change)}</td><td data-col="H">${fmt(o.H)}</td>
        <td data-col="E">${o.E}</td><td>${fmt(o.rho)}</td><td data-col="C">${fmt(o.C)}</td></tr>`);
    }
    table.querySelector('tbody').innerHTML = rows.join('') || '<tr><td colspan="10">Add an episode.</td></tr>';
    this.last = answer.outputs;
  }
}
