//! The field's statistics of a comparison (see [`crate::experiments::stats`]), per algorithm and
//! per pair of algorithms, over the runs' final greedy success, average score and sample
//! efficiency: `field.csv`, `pairs.csv`, a section of `summary.md`, and `marl-eval.json` (the
//! layout of `marl-eval`'s raw data: environment, task, algorithm, run, absolute metrics).
//! Every seed's value is in `runs.csv` beside them.

use crate::experiments::stats::RESAMPLES;
use crate::experiments::stats::{bootstrap, improvement, iqm, mean, Interval, BOOTSTRAP_SEED};
use crate::experiments::summary::{groups as keys, RunSummary};
use crate::rng::Rng;

/// The metrics the statistics are taken of, by `runs.csv` column; `true` where higher is better.
pub const METRICS: [(&str, bool); 3] = [
    ("greedy_success", true),
    ("avg_score", true),
    ("episode_to_50", false),
];

fn value(r: &RunSummary, metric: &str) -> f64 {
    match metric {
        "greedy_success" => r.greedy_success,
        "avg_score" => r.avg_score,
        _ => r.episode_to_50,
    }
}

/// Every known value of `metric` over the runs of (experiment, algorithm).
fn scores(runs: &[RunSummary], experiment: &str, algorithm: &str, metric: &str) -> Vec<f64> {
    runs.iter()
        .filter(|r| r.experiment == experiment && r.algorithm == algorithm)
        .map(|r| value(r, metric))
        .filter(|x| !x.is_nan())
        .collect()
}

/// One algorithm's IQM and mean of each metric, with their intervals.
#[derive(Clone, Debug, PartialEq)]
pub struct AlgoField {
    pub experiment: String,
    pub algorithm: String,
    pub runs: usize,
    /// (IQM, mean) per [`METRICS`] entry.
    pub stats: Vec<(Interval, Interval)>,
    /// Runs whose `episode_to_50` is censored at the budget.
    pub censored: usize,
}

/// P(X > Y) of one metric for one pair (for `episode_to_50`, P(X reaches 50 % sooner)).
#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    pub experiment: String,
    pub x: String,
    pub y: String,
    pub metric: &'static str,
    pub p: Interval,
}

/// Each interval from its own generator seeded with [`BOOTSTRAP_SEED`], so that adding an
/// algorithm or a metric changes no other interval.
fn rng() -> Rng {
    Rng::new(BOOTSTRAP_SEED)
}

pub fn algo_fields(runs: &[RunSummary]) -> Vec<AlgoField> {
    keys(runs)
        .into_iter()
        .map(|(experiment, algorithm)| {
            let stats = METRICS
                .iter()
                .map(|(m, _)| {
                    let xs = scores(runs, &experiment, &algorithm, m);
                    (
                        bootstrap(&xs, iqm, RESAMPLES, &mut rng()),
                        bootstrap(&xs, mean, RESAMPLES, &mut rng()),
                    )
                })
                .collect();
            let mine = runs
                .iter()
                .filter(|r| r.experiment == experiment && r.algorithm == algorithm);
            AlgoField {
                runs: mine.clone().count(),
                censored: mine.filter(|r| r.censored_50).count(),
                stats,
                experiment,
                algorithm,
            }
        })
        .collect()
}

/// P(X > Y) for every ordered pair of algorithms of an experiment and every metric.
pub fn pairs(runs: &[RunSummary]) -> Vec<Pair> {
    let keys = keys(runs);
    let mut out = Vec::new();
    for (ex, x) in &keys {
        for (ey, y) in &keys {
            if ex != ey || x == y {
                continue;
            }
            for (m, higher) in METRICS {
                let (mut a, mut b) = (scores(runs, ex, x, m), scores(runs, ex, y, m));
                if !higher {
                    // Sooner is better: X improves on Y where its episode count is lower.
                    a.iter_mut().chain(b.iter_mut()).for_each(|v| *v = -*v);
                }
                out.push(Pair {
                    experiment: ex.clone(),
                    x: x.clone(),
                    y: y.clone(),
                    metric: m,
                    p: improvement(&a, &b, RESAMPLES, &mut rng()),
                });
            }
        }
    }
    out
}

/// `field.csv`: one line per algorithm, each metric's IQM and mean with their intervals.
pub fn field_csv(fields: &[AlgoField]) -> String {
    let mut head = vec!["experiment".to_string(), "algorithm".into(), "runs".into()];
    for (m, _) in METRICS {
        for s in ["iqm", "iqm_lo", "iqm_hi", "mean", "mean_lo", "mean_hi"] {
            head.push(format!("{m}_{s}"));
        }
    }
    head.push("censored_50".into());
    let mut out = head.join(",") + "\n";
    for f in fields {
        let mut cells = vec![
            f.experiment.clone(),
            f.algorithm.clone(),
            f.runs.to_string(),
        ];
        for (q, m) in &f.stats {
            for v in [q.point, q.lo, q.hi, m.point, m.lo, m.hi] {
                cells.push(format!("{v}"));
            }
        }
        cells.push(f.censored.to_string());
        out += &(cells.join(",") + "\n");
    }
    out
}

/// `pairs.csv`: P(X > Y) and its interval per pair and metric.
pub fn pairs_csv(pairs: &[Pair]) -> String {
    let mut out = String::from("experiment,x,y,metric,p,p_lo,p_hi\n");
    for p in pairs {
        out += &format!(
            "{},{},{},{},{},{},{}\n",
            p.experiment, p.x, p.y, p.metric, p.p.point, p.p.lo, p.p.hi
        );
    }
    out
}

fn ci(i: &Interval, digits: usize) -> String {
    if i.point.is_nan() {
        "-".into()
    } else {
        format!("{:.d$} [{:.d$}, {:.d$}]", i.point, i.lo, i.hi, d = digits)
    }
}

/// The section of `summary.md`: IQM and mean with 95 % intervals, then P(X > Y).
pub fn field_md(fields: &[AlgoField], pairs: &[Pair]) -> String {
    let mut out = format!(
        "\n## The field's statistics\n\nInterquartile mean (IQM) and mean over runs, each with \
         a 95 % percentile bootstrap interval ({RESAMPLES} resamples of the runs, seed \
         {BOOTSTRAP_SEED}; Agarwal et al. 2021). Episodes to 50 %: the end of the first block \
         of 100 whose success reaches 50 %; a run that never does counts as its budget \
         (censored).\n\n| experiment | algorithm | runs | greedy success, IQM | greedy success, \
         mean | avg score, IQM | avg score, mean | episodes to 50 %, IQM | censored |\n\
         |---|---|---|---|---|---|---|---|---|\n"
    );
    for f in fields {
        out += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} / {} |\n",
            f.experiment,
            f.algorithm,
            f.runs,
            ci(&f.stats[0].0, 3),
            ci(&f.stats[0].1, 3),
            ci(&f.stats[1].0, 2),
            ci(&f.stats[1].1, 2),
            ci(&f.stats[2].0, 0),
            f.censored,
            f.runs
        );
    }
    out += "\nProbability of improvement P(X > Y) with its 95 % interval (X's and Y's runs \
            resampled apart); for episodes to 50 %, P(X gets there sooner). An interval that \
            excludes 0.5 tells the two apart.\n\n| experiment | X | Y | greedy success | avg \
            score | episodes to 50 % |\n|---|---|---|---|---|---|\n";
    let mut k = 0;
    while k + METRICS.len() <= pairs.len() {
        let p = &pairs[k..k + METRICS.len()];
        out += &format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            p[0].experiment,
            p[0].x,
            p[0].y,
            ci(&p[0].p, 2),
            ci(&p[1].p, 2),
            ci(&p[2].p, 2)
        );
        k += METRICS.len();
    }
    out
}

/// The runs' absolute metrics in `marl-eval`'s raw-data layout:
/// `{env: {task: {algorithm: {"seed_<k>": {"absolute_metrics": {metric: [value]}}}}}}`.
pub fn marl_eval_json(runs: &[RunSummary]) -> serde_json::Value {
    let mut root = serde_json::Map::new();
    for r in runs {
        let metrics: serde_json::Map<String, serde_json::Value> = METRICS
            .iter()
            .map(|(m, _)| {
                let v = value(r, m);
                let v = if v.is_nan() {
                    serde_json::Value::Null
                } else {
                    v.into()
                };
                (m.to_string(), serde_json::json!([v]))
            })
            .collect();
        let task = root
            .entry("mpe-target-search")
            .or_insert_with(|| serde_json::json!({}))
            .as_object_mut()
            .expect("an object")
            .entry(r.experiment.clone())
            .or_insert_with(|| serde_json::json!({}));
        task.as_object_mut()
            .expect("an object")
            .entry(r.algorithm.clone())
            .or_insert_with(|| serde_json::json!({}))
            .as_object_mut()
            .expect("an object")
            .insert(
                format!("seed_{}", r.seed),
                serde_json::json!({ "absolute_metrics": metrics }),
            );
    }
    serde_json::Value::Object(root)
}
