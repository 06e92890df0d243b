// Per-episode charts with uPlot: returns, score and success rate, H/E/C on a shared x, losses.
// Rows arrive as Float32Arrays laid out by the Rust schema (schema.metrics.columns).
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

const MAX_POINTS = 4000; // beyond this, episodes are averaged into buckets
const WINDOW = 100; // smoothing and rolling success window, in episodes
const RUN_COLORS = { maddpg: '#1f5fbf', 'maddpg-icm': '#c0392b', 'maddpg-e': '#1e8e3e' };

/** Column store of one run's rows. */
export class Run {
  constructor(name, columns) {
    this.name = name;
    this.columns = columns;
    this.data = Object.fromEntries(columns.map((c) => [c, []]));
    this.n = 0;
  }

  push(flat) {
    const w = this.columns.length;
    for (let r = 0; r + w <= flat.length; r += w) {
      this.columns.forEach((c, k) => this.data[c].push(flat[r + k]));
      this.n += 1;
    }
  }

  row(i) {
    return Object.fromEntries(this.columns.map((c) => [c, this.data[c][i]]));
  }

  /** Trailing moving average of a column over WINDOW episodes (score/5 -> success rate). */
  smooth(col, scale = 1) {
    const v = this.data[col];
    const out = new Array(v.length);
    let sum = 0;
    let cnt = 0;
    for (let i = 0; i < v.length; i++) {
      const x = Number.isFinite(v[i]) ? v[i] : 0;
      sum += x;
      cnt += 1;
      if (i >= WINDOW) {
        const y = v[i - WINDOW];
        sum -= Number.isFinite(y) ? y : 0;
        cnt -= 1;
      }
      out[i] = (sum / cnt) * scale;
    }
    return out;
  }
}

/** Averages `ys` (arrays aligned with `x`) into at most MAX_POINTS buckets. */
function bucket(x, ys) {
  if (x.length <= MAX_POINTS) return [x, ...ys];
  const k = Math.ceil(x.length / MAX_POINTS);
  const mean = (a) => {
    const out = [];
    for (let i = 0; i < a.length; i += k) {
      let s = 0;
      let c = 0;
      for (let j = i; j < Math.min(i + k, a.length); j++) {
        if (a[j] != null && Number.isFinite(a[j])) {
          s += a[j];
          c += 1;
        }
      }
      out.push(c ? s / c : null);
    }
    return out;
  };
  return [mean(x), ...ys.map(mean)];
}

/**
 * Dashed lines where a slider changed, and a shaded band over the run's demonstration episodes
 * (`train.demo_episodes`: a scripted team plays them, so their success is the script's).
 */
function markPlugin(getMarks, getDemos) {
  return {
    hooks: {
      draw: (u) => {
        const { ctx } = u;
        ctx.save();
        const demos = getDemos();
        if (demos > 0 && u.scales.x.max > 1) { // not on a chart with no episodes yet
          const x0 = Math.max(u.bbox.left, u.valToPos(0, 'x', true));
          const x1 = Math.min(u.bbox.left + u.bbox.width, u.valToPos(demos, 'x', true));
          if (x1 > x0) {
            ctx.fillStyle = 'rgba(138, 92, 214, 0.08)';
            ctx.fillRect(x0, u.bbox.top, x1 - x0, u.bbox.height);
            ctx.fillStyle = '#6b4aa8';
            ctx.font = `${Math.round(11 * devicePixelRatio)}px sans-serif`;
            ctx.textAlign = 'left';
            ctx.textBaseline = 'top';
            ctx.fillText('script demonstrations', x0 + 4, u.bbox.top + 4 * devicePixelRatio);
          }
        }
        ctx.strokeStyle = '#8a5cd6';
        ctx.setLineDash([4, 4]);
        ctx.lineWidth = 1.5;
        for (const ep of getMarks()) {
          const cx = u.valToPos(ep, 'x', true);
          if (cx < u.bbox.left || cx > u.bbox.left + u.bbox.width) continue;
          ctx.beginPath();
          ctx.moveTo(cx, u.bbox.top);
          ctx.lineTo(cx, u.bbox.top + u.bbox.height);
          ctx.stroke();
        }
        ctx.restore();
      },
    },
  };
}

/**
 * Draws a shipped reference (mean and one-standard-deviation band per algorithm, see
 * reference.js) under a chart's live series, lighter and dashed. `pick(ref)` gives
 * `[{ name, x, mean, std }]` for this chart, already in its units.
 */
function referencePlugin(pick, scale) {
  return {
    hooks: {
      draw: [
        (u) => {
          const curves = pick();
          if (!curves.length) return;
          const { ctx } = u;
          ctx.save();
          ctx.beginPath();
          ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
          ctx.clip();
          for (const c of curves) {
            const px = (i) => u.valToPos(c.x[i], 'x', true);
            const py = (v) => u.valToPos(v, scale, true);
            const ok = c.x.map((_, i) => Number.isFinite(c.mean[i]));
            const color = RUN_COLORS[c.name] || '#777';
            ctx.fillStyle = `${color}22`;
            ctx.beginPath();
            let first = true;
            c.x.forEach((_, i) => {
              if (!ok[i]) return;
              const y = py(c.mean[i] + (c.std[i] || 0));
              if (first) ctx.moveTo(px(i), y); else ctx.lineTo(px(i), y);
              first = false;
            });
            for (let i = c.x.length - 1; i >= 0; i--) if (ok[i]) ctx.lineTo(px(i), py(c.mean[i] - (c.std[i] || 0)));
            ctx.closePath();
            ctx.fill();
            ctx.strokeStyle = `${color}aa`;
            ctx.setLineDash([6, 4]);
            ctx.lineWidth = 1.5;
            ctx.beginPath();
            first = true;
            c.x.forEach((_, i) => {
              if (!ok[i]) return;
              if (first) ctx.moveTo(px(i), py(c.mean[i])); else ctx.lineTo(px(i), py(c.mean[i]));
              first = false;
            });
            ctx.stroke();
          }
          ctx.restore();
        },
      ],
    },
  };
}

/**
 * A chart of a shipped reference alone (no live run): one column of every algorithm, mean and
 * one-standard-deviation band, times `k`; the paper-scale panel (paper.js) draws three.
 */
export function referenceChart(el, ref, col, k, title, height = 170) {
  const curves = curvesOf(ref, col, k);
  let { lo, hi, xmax } = extentOf(curves);
  xmax = Math.max(xmax, 1);
  if (!Number.isFinite(lo)) [lo, hi] = [0, 1];
  const pad = (hi - lo) * 0.05 || 1;
  el.innerHTML = '';
  const opts = {
    title,
    width: Math.max(260, el.clientWidth || 400),
    height,
    scales: { x: { time: false, range: () => [0, xmax] }, y: { range: () => [lo - pad, hi + pad] } },
    // Legend entries only: the curves are drawn by the reference plugin, not as series.
    series: [{ label: 'episode' }, ...curves.map((c) => ({ label: c.name, stroke: RUN_COLORS[c.name], width: 0, points: { show: false } }))],
    axes: [{ label: 'episode' }, {}],
    legend: { live: false },
    plugins: [referencePlugin(() => curves, 'y')],
  };
  return new uPlot(opts, [[0, xmax], ...curves.map(() => [null, null])], el);
}

/** Per series, the index of its latest value (legends show it when nothing is hovered). */
function latestIdxs(u) {
  return u.data.map((col) => {
    for (let i = col.length - 1; i >= 0; i--) if (col[i] != null) return i;
    return null;
  });
}

/** A reference's curves of column `col` times `k`, per algorithm (only `only` if given). */
function curvesOf(ref, col, k, only) {
  return Object.entries(ref.algorithms)
    .filter(([name]) => !only || name === only)
    .map(([name, a]) => ({
      name,
      x: a.episode,
      mean: a.columns[col].mean.map((v) => (v == null ? NaN : v * k)),
      std: a.columns[col].std.map((v) => (v == null ? 0 : v * k)),
    }));
}

/** The band's lowest and highest values and the last episode over `curves`. */
function extentOf(curves) {
  let lo = Infinity;
  let hi = -Infinity;
  let xmax = 0;
  for (const c of curves) {
    c.mean.forEach((m, i) => {
      if (!Number.isFinite(m)) return;
      lo = Math.min(lo, m - c.std[i]);
      hi = Math.max(hi, m + c.std[i]);
    });
    xmax = Math.max(xmax, ...c.x);
  }
  return { lo, hi, xmax };
}

/** What each chart draws of a reference: the column, a scale factor and which algorithms. */
const REFERENCE_OF = {
  reward: { col: 'return_ext', k: 1 },
  score: { col: 'score', k: 20 }, // score 5 per success -> %
  emotion: { col: 'H', k: 1, only: 'maddpg-e' },
};

export class Charts {
  constructor(els, onHover) {
    this.els = els;
    this.onHover = onHover;
    this.plots = {};
    this.marks = [];
    this.demos = 0; // episodes played by the demonstrating script (train.demo_episodes)
    this.runs = [];
    this.signature = '';
    this.reference = null;
  }

  /** The shipped reference (reference.js), drawn under the live curves; null for none. */
  setReference(ref) {
    this.reference = ref;
    if (this.runs.length) this.setup(this.runs);
  }

  /** The reference curves of chart `key`, in its units. */
  referenceCurves(key) {
    const ref = this.reference;
    const what = REFERENCE_OF[key];
    if (!ref || !what) return [];
    return curvesOf(ref, what.col, what.k, what.only);
  }

  referenceExtent(key) {
    return extentOf(this.referenceCurves(key));
  }

  width(el) {
    return Math.max(280, el.clientWidth || 600);
  }

  make(key, title, series, axes, height = 190, refScale = 'y') {
    const el = this.els[key];
    if (this.plots[key]) this.plots[key].destroy();
    el.innerHTML = '';
    const ext = () => this.referenceExtent(key);
    const widen = (lo, hi) => {
      const e = ext();
      const a = Math.min(lo ?? Infinity, e.lo);
      const b = Math.max(hi ?? -Infinity, e.hi);
      if (!Number.isFinite(a) || !Number.isFinite(b)) return [lo ?? 0, hi ?? 1];
      const pad = (b - a) * 0.05 || 1;
      return [a - pad, b + pad];
    };
    const scales = {
      x: { time: false, range: (u, lo, hi) => [Math.min(lo ?? 0, 0), Math.max(hi ?? 1, ext().xmax, 1)] },
      [refScale]: { range: (u, lo, hi) => widen(lo, hi) },
    };
    const opts = {
      title,
      width: this.width(el),
      height,
      scales,
      series: [{ label: 'episode' }, ...series],
      axes: [{ label: 'episode' }, ...axes],
      legend: { live: true },
      cursor: { sync: { key: 'episodes' } },
      plugins: [markPlugin(() => this.marks, () => this.demos), referencePlugin(() => this.referenceCurves(key), refScale)],
      hooks: {
        setCursor: [
          (u) => {
            const i = u.cursor.idx;
            if (i != null && u.data[0][i] != null) this.onHover(Math.round(u.data[0][i]));
            // Nothing hovered: the legend shows each series' latest value, not "--".
            else if (i == null) queueMicrotask(() => u.setLegend({ idxs: latestIdxs(u) }, false));
          },
        ],
      },
    };
    const empty = [[], ...series.map(() => [])];
    this.plots[key] = new uPlot(opts, empty, el);
  }

  /** Rebuilds the charts' series for `runs` (one run, or three in compare mode). */
  setup(runs) {
    this.runs = runs;
    const compare = runs.length > 1;
    const line = (label, stroke, extra = {}) => ({ label, stroke, width: 1.5, ...extra });
    const faint = (label, stroke) => ({ label, stroke, width: 1, alpha: 0.3, points: { show: false } });
    if (compare) {
      const per = (suffix) => runs.map((r) => line(`${r.name} ${suffix}`, RUN_COLORS[r.name]));
      this.make('reward', 'Extrinsic return per episode (smoothed over 100)', per('return_ext'), [{ label: 'return' }]);
      this.make('score', 'Rolling success rate (%)', per('success %'), [{ label: '%' }]);
      this.make('emotion', 'Emotion: H (steady state)', per('H'), [{ label: 'H' }]);
      this.make('loss', 'Critic loss', per('critic'), [{ label: 'loss' }], 150);
    } else {
      this.make('reward', 'Return per episode', [
        faint('return_ext', '#1f5fbf'),
        line('return_ext (smoothed)', '#1f5fbf'),
        faint('return_total', '#1e8e3e'),
        line('return_total (smoothed)', '#1e8e3e'),
      ], [{ label: 'return' }]);
      this.make('score', 'Success and search time', [
        line('success % (rolling 100)', '#1e8e3e', { scale: '%' }),
        line('search time s (smoothed)', '#b36b00', { scale: 's' }),
      ], [{ label: '%', scale: '%' }, { label: 's', scale: 's', side: 1 }], 190, '%');
      this.make('emotion', 'Emotion per episode: H, E, C (eqs. 10-14)', [
        line('H', '#6a3d9a', { scale: 'H' }),
        { label: 'E', stroke: '#e31a1c', scale: 'EC', width: 0, points: { show: true, size: 3 } },
        line('C', '#ff7f00', { scale: 'EC' }),
      ], [{ label: 'H', scale: 'H' }, { label: 'E, C', scale: 'EC', side: 1 }], 190, 'H');
      this.make('loss', 'Losses', [
        line('critic', '#444'), line('actor', '#999'), line('icm', '#c0392b'),
      ], [{ label: 'loss' }], 150);
    }
    this.signature = runs.map((r) => r.name).join(',');
  }

  redraw() {
    const runs = this.runs;
    if (!runs.length) return;
    const set = (key, x, ys) => {
      const p = this.plots[key];
      if (!p) return;
      // Before any row, two empty points span the reference so that it is drawn at once.
      if (!x.length && this.reference) {
        p.setData([[0, this.referenceExtent(key).xmax || 1], ...ys.map(() => [null, null])]);
      } else p.setData(bucket(x, ys));
      if (p.cursor.idx == null) p.setLegend({ idxs: latestIdxs(p) }, false);
    };
    if (runs.length > 1) {
      const n = Math.max(...runs.map((r) => r.n));
      const x = Array.from({ length: n }, (_, i) => i + 1);
      const pad = (a) => a.concat(new Array(n - a.length).fill(null));
      set('reward', x, runs.map((r) => pad(r.smooth('return_ext'))));
      set('score', x, runs.map((r) => pad(r.smooth('score', 20))));
      set('emotion', x, runs.map((r) => pad(r.data.H.slice())));
      set('loss', x, runs.map((r) => pad(r.data.critic_loss.map((v) => (Number.isFinite(v) ? v : null)))));
      return;
    }
    const r = runs[0];
    const d = r.data;
    // Copies: uPlot keeps the arrays it is given, and ours keep growing as rows arrive.
    const x = d.episode.slice();
    const finite = (a) => a.map((v) => (Number.isFinite(v) ? v : null));
    set('reward', x, [d.return_ext.slice(), r.smooth('return_ext'), d.return_total.slice(), r.smooth('return_total')]);
    set('score', x, [r.smooth('score', 20), r.smooth('search_time')]);
    set('emotion', x, [d.H.slice(), d.E.slice(), finite(d.C)]);
    set('loss', x, [finite(d.critic_loss), finite(d.actor_loss), finite(d.icm_loss)]);
  }

  resize() {
    for (const [k, p] of Object.entries(this.plots)) p.setSize({ width: this.width(this.els[k]), height: p.height });
  }
}
