//! What a comparison reports: per run, the paper's three figures and our own, all computed from
//! the run's [`Curve`] (so a folder of `curve.csv` files alone gives the same summary as the
//! full per-episode CSVs); per algorithm, their mean and standard deviation over seeds.
//!
//! Per run (section 4 of the paper, and the experiments issue):
//! - `avg_reward`: mean over all episodes of `return_total` (the paper's average reward, its
//!   intrinsic part included); `avg_reward_ext`: the same of `return_ext`, the fair comparison;
//! - `avg_score` (5 per searched episode) and `avg_search_time` (s), over all episodes;
//! - `success_last10`: the share of searched episodes in the last 10 % of the run, in whole
//!   blocks of 100 (the last `max(1, round(blocks / 10))` blocks);
//! - `greedy_success`: the final model's greedy success over 200 evaluation episodes (from the
//!   run's `summary.json`);
//! - `convergence_episode`: the first episode after which the 500-episode moving average of the
//!   score stays within 10 % of its final value, on block boundaries (the moving average at a
//!   block is the mean over it and the four before it);
//! - `greedy_team_share`: of the greedy evaluation's catches, the share with a second chaser
//!   within 0.3 of the target (a team's catch; from `summary.json`);
//! - the learners' windows (from `summary.json`, see [`learners_windows`]): the training
//!   episodes' own success in every window of [`WINDOW`] episodes after the last demonstration,
//!   as the page's rolling success shows it: `window_first_60`, the episode whose window first
//!   reaches [`SOLVED`]; `window_low_after`, the lowest window from there on; `window_last`.
//!
//! - `episode_to_50` (sample efficiency): the last episode of the first block of 100 whose
//!   success reaches 50 %; a run that never gets there counts as its budget, censored
//!   (`censored_50` = 1).
//!
//! Runs gathered before a figure existed have NaN for it (`-` in `summary.md`).
//!
//! ```
//! use maddpg_e::experiments::summary::convergence_episode;
//! // Moving averages per block end (100, 200, ...): the last is 4.0; from block 3 on every value
//! // is within 0.4 of it, so the score has converged after episode 300.
//! assert_eq!(convergence_episode(&[(100, 0.0), (200, 1.0), (300, 3.8), (400, 4.2), (500, 4.0)]), Some(300));
//! ```

use crate::error::{Error, Result};
use crate::experiments::curve::Curve;
pub use crate::experiments::windows::{learners_windows, Windows, SOLVED, WINDOW};

/// The paper's Tables 4 (fixed starts) and 5 (random starts): average reward, average score,
/// average search time (s) over 30,000 episodes.
pub fn paper_values(experiment: &str, algorithm: &str) -> Option<[f64; 3]> {
    let table4 = experiment == "fixed1" || experiment == "fixed2";
    match (table4, experiment == "random", algorithm) {
        (true, _, "maddpg-e") => Some([8.94, 3.67, 3.84]),
        (true, _, "maddpg-icm") => Some([8.55, 3.59, 4.28]),
        (true, _, "maddpg") => Some([6.45, 2.68, 4.73]),
        (_, true, "maddpg-e") => Some([9.26, 3.79, 3.68]),
        (_, true, "maddpg-icm") => Some([8.63, 3.46, 4.12]),
        (_, true, "maddpg") => Some([6.83, 2.54, 4.57]),
        _ => None,
    }
}

/// One run's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    pub algorithm: String,
    pub experiment: String,
    pub seed: u64,
    pub episodes: usize,
    pub avg_reward: f64,
    pub avg_reward_ext: f64,
    pub avg_score: f64,
    pub avg_search_time: f64,
    pub success_last10: f64,
    /// NaN when the run has no greedy evaluation.
    pub greedy_success: f64,
    /// None for an empty curve.
    pub convergence_episode: Option<usize>,
    /// NaN when unknown (a run from before the figure, or no greedy catch).
    pub greedy_team_share: f64,
    /// The learners' windows; NaN when unknown, `first` also when no window reached 60 %.
    pub windows: Windows,
    /// Sample efficiency: see the module; the budget when `censored_50`.
    pub episode_to_50: f64,
    pub censored_50: bool,
}

/// The moving-average rule above, on `(last episode of block, moving average)` pairs.
pub fn convergence_episode(ma: &[(usize, f64)]) -> Option<usize> {
    let &(_, last) = ma.last()?;
    let tol = 0.1 * last.abs();
    let mut at = ma.len() - 1;
    while at > 0 && (ma[at - 1].1 - last).abs() <= tol {
        at -= 1;
    }
    Some(ma[at].0)
}

fn weighted(blocks: &[crate::experiments::curve::Block], col: &str) -> f64 {
    let n: usize = blocks.iter().map(|b| b.episodes).sum();
    blocks
        .iter()
        .map(|b| b.get(col) * b.episodes as f64)
        .sum::<f64>()
        / n.max(1) as f64
}

impl RunSummary {
    /// The figures of a run from its curve and its greedy success (NaN if unknown); the team
    /// share and the windows are unknown until [`RunSummary::with_run`] gives them.
    pub fn from_curve(curve: &Curve, greedy_success: f64) -> Result<RunSummary> {
        let b = &curve.blocks;
        let first = b
            .first()
            .ok_or_else(|| Error::Input("a run with no finished episode".into()))?;
        let name = |codes: &[&str], x: f64| codes[x as usize].to_string();
        let tail = ((b.len() as f64 / 10.0).round() as usize).max(1);
        let reached = b.iter().find(|blk| blk.get("score") / 5.0 >= 0.5);
        let ma: Vec<(usize, f64)> = (0..b.len())
            .map(|k| {
                let w = &b[k.saturating_sub(4)..=k];
                (b[k].last_episode, weighted(w, "score"))
            })
            .collect();
        Ok(RunSummary {
            algorithm: name(
                &crate::learn::metrics::ALGORITHM_CODES,
                first.get("algorithm"),
            ),
            experiment: name(
                &crate::learn::metrics::EXPERIMENT_CODES,
                first.get("experiment"),
            ),
            seed: first.get("seed") as u64,
            episodes: curve.episodes(),
            avg_reward: weighted(b, "return_total"),
            avg_reward_ext: weighted(b, "return_ext"),
            avg_score: weighted(b, "score"),
            avg_search_time: weighted(b, "search_time"),
            success_last10: weighted(&b[b.len() - tail..], "score") / 5.0,
            greedy_success,
            convergence_episode: convergence_episode(&ma),
            greedy_team_share: f64::NAN,
            windows: Windows::UNKNOWN,
            episode_to_50: reached.map_or(curve.episodes(), |blk| blk.last_episode) as f64,
            censored_50: reached.is_none(),
        })
    }
}

impl RunSummary {
    /// With the team share and the learners' windows of the run's `summary.json` (unknown
    /// where it has none).
    pub fn with_run(mut self, summary: &serde_json::Value) -> RunSummary {
        self.greedy_team_share = summary["greedy_team_share"].as_f64().unwrap_or(f64::NAN);
        self.windows = Windows::from_json(&summary["learners_window"]);
        self
    }
}

/// Mean and sample standard deviation (n - 1; 0 for one value). NaNs are left out.
pub fn mean_std(xs: &[f64]) -> (f64, f64) {
    let v: Vec<f64> = xs.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64
    } else {
        0.0
    };
    (m, var.sqrt())
}

/// One algorithm's runs, each by its curve (the figures' and the reference's input).
#[derive(Clone)]
pub struct Series<'a> {
    pub algorithm: &'a str,
    pub curves: Vec<&'a Curve>,
}

/// Per block: (last episode, mean over seeds, std over seeds).
pub type Band = Vec<(f64, f64, f64)>;

/// The [`Band`] of column `col` over the blocks every seed's curve has.
pub fn band(curves: &[&Curve], col: &str) -> Band {
    let n = curves.iter().map(|c| c.blocks.len()).min().unwrap_or(0);
    (0..n)
        .map(|k| {
            let xs: Vec<f64> = curves.iter().map(|c| c.blocks[k].get(col)).collect();
            let (m, s) = mean_std(&xs);
            (curves[0].blocks[k].last_episode as f64, m, s)
        })
        .collect()
}

/// One algorithm's figures over its seeds.
#[derive(Clone, Debug, PartialEq)]
pub struct AlgoSummary {
    pub experiment: String,
    pub algorithm: String,
    pub seeds: Vec<u64>,
    /// (mean, std) of each [`RunSummary`] figure, in [`FIGURES`] order.
    pub figures: Vec<(f64, f64)>,
    /// Seeds whose greedy success reached [`SOLVED`].
    pub seeds_solved: usize,
    /// Seeds whose learners' windows held (reached [`SOLVED`], none below after), and seeds
    /// whose windows are known.
    pub windows_held: (usize, usize),
}

/// The figures summarised over seeds, by column name.
pub const FIGURES: [&str; 13] = [
    "avg_reward",
    "avg_reward_ext",
    "avg_score",
    "avg_search_time",
    "success_last10",
    "greedy_success",
    "convergence_episode",
    "greedy_team_share",
    "window_first_60",
    "window_low_after",
    "window_last",
    "episode_to_50",
    "censored_50",
];

fn figure(r: &RunSummary, k: usize) -> f64 {
    match k {
        0 => r.avg_reward,
        1 => r.avg_reward_ext,
        2 => r.avg_score,
        3 => r.avg_search_time,
        4 => r.success_last10,
        5 => r.greedy_success,
        6 => r.convergence_episode.map_or(f64::NAN, |e| e as f64),
        7 => r.greedy_team_share,
        8 => r.windows.first,
        9 => r.windows.low_after,
        10 => r.windows.last,
        11 => r.episode_to_50,
        _ => r.censored_50 as u8 as f64,
    }
}

/// The (experiment, algorithm) groups of `runs`, in the order they first appear.
pub fn groups(runs: &[RunSummary]) -> Vec<(String, String)> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in runs {
        let k = (r.experiment.clone(), r.algorithm.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys
}

/// Groups runs by (experiment, algorithm), in the order algorithms first appear.
pub fn summarise(runs: &[RunSummary]) -> Vec<AlgoSummary> {
    groups(runs)
        .into_iter()
        .map(|(experiment, algorithm)| {
            let mine: Vec<&RunSummary> = runs
                .iter()
                .filter(|r| r.experiment == experiment && r.algorithm == algorithm)
                .collect();
            AlgoSummary {
                seeds: mine.iter().map(|r| r.seed).collect(),
                figures: (0..FIGURES.len())
                    .map(|k| mean_std(&mine.iter().map(|r| figure(r, k)).collect::<Vec<_>>()))
                    .collect(),
                seeds_solved: mine.iter().filter(|r| r.greedy_success >= SOLVED).count(),
                windows_held: (
                    mine.iter().filter(|r| r.windows.held()).count(),
                    mine.iter().filter(|r| !r.windows.last.is_nan()).count(),
                ),
                experiment,
                algorithm,
            }
        })
        .collect()
}

/// `summary.csv`: one line per algorithm, each figure's mean and standard deviation.
pub fn summary_csv(algos: &[AlgoSummary]) -> String {
    let mut head = vec!["experiment".to_string(), "algorithm".into(), "seeds".into()];
    for f in FIGURES {
        head.push(format!("{f}_mean"));
        head.push(format!("{f}_std"));
    }
    head.push("seeds_greedy_60".into());
    head.push("seeds_windows_held".into());
    let mut out = head.join(",") + "\n";
    for a in algos {
        let mut cells = vec![
            a.experiment.clone(),
            a.algorithm.clone(),
            a.seeds.len().to_string(),
        ];
        for (m, s) in &a.figures {
            cells.push(format!("{m}"));
            cells.push(format!("{s}"));
        }
        cells.push(a.seeds_solved.to_string());
        cells.push(a.windows_held.0.to_string());
        out += &(cells.join(",") + "\n");
    }
    out
}

/// `runs.csv`: every run's figures, one line per seed (every seed is shown, not the good ones).
pub fn runs_csv(runs: &[RunSummary]) -> String {
    let mut out = format!("experiment,algorithm,seed,episodes,{}\n", FIGURES.join(","));
    for r in runs {
        let figs: Vec<String> = (0..FIGURES.len())
            .map(|k| format!("{}", figure(r, k)))
            .collect();
        out += &format!(
            "{},{},{},{},{}\n",
            r.experiment,
            r.algorithm,
            r.seed,
            r.episodes,
            figs.join(",")
        );
    }
    out
}

/// A figure to `digits` places, `-` when unknown.
fn num(x: f64, digits: usize) -> String {
    if x.is_nan() {
        "-".into()
    } else {
        format!("{x:.digits$}")
    }
}

fn pm((m, s): (f64, f64), digits: usize) -> String {
    if m.is_nan() {
        "-".into()
    } else {
        format!("{m:.digits$} ± {s:.digits$}")
    }
}

/// `summary.md`: ours beside the paper's Tables 4 and 5, then every seed.
pub fn summary_md(algos: &[AlgoSummary], runs: &[RunSummary], command: &str) -> String {
    let mut out = String::from("# Comparison summary\n\n");
    out += &format!("Made by `{command}`.\n\n");
    out += "Mean ± standard deviation over seeds (n - 1). Average reward is the mean over all \
            episodes of the episode's summed team reward, intrinsic part included (the paper \
            does not say; `return_total`); the extrinsic-only figure is the fair comparison. \
            Paper: Table 4 (fixed starts) or Table 5 (random starts), 30,000 episodes.\n\n";
    out += "| experiment | algorithm | seeds | avg reward (paper) | avg reward | avg reward, extrinsic | \
            avg score (paper) | avg score | search time s (paper) | search time s | success, last 10 % | \
            greedy success (200) | seeds >= 60 % greedy | convergence episode | team share (greedy) | \
            learners' windows held |\n";
    out += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for a in algos {
        let p = paper_values(&a.experiment, &a.algorithm);
        let pv = |k: usize| p.map_or("-".to_string(), |v| format!("{:.2}", v[k]));
        let f = &a.figures;
        out += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} / {} | {} | {} | {} |\n",
            a.experiment,
            a.algorithm,
            a.seeds.len(),
            pv(0),
            pm(f[0], 2),
            pm(f[1], 2),
            pv(1),
            pm(f[2], 2),
            pv(2),
            pm(f[3], 2),
            pm(f[4], 3),
            pm(f[5], 3),
            a.seeds_solved,
            a.seeds.len(),
            pm(f[6], 0),
            pm(f[7], 2),
            match a.windows_held {
                (_, 0) => "-".to_string(),
                (held, known) => format!("{held} / {known}"),
            },
        );
    }
    out += "\n## Every run\n\n| experiment | algorithm | seed | episodes | avg reward | avg reward, extrinsic | \
            avg score | search time s | success, last 10 % | greedy success | convergence episode | \
            team share | window first 60 % | window lowest after | window last |\n";
    out += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for r in runs {
        out += &format!(
            "| {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.3} | {} | {} | {} | {} | {} | {} |\n",
            r.experiment,
            r.algorithm,
            r.seed,
            r.episodes,
            r.avg_reward,
            r.avg_reward_ext,
            r.avg_score,
            r.avg_search_time,
            r.success_last10,
            if r.greedy_success.is_nan() {
                "-".into()
            } else {
                format!("{:.3}", r.greedy_success)
            },
            r.convergence_episode.map_or("-".into(), |e| e.to_string()),
            num(r.greedy_team_share, 2),
            num(r.windows.first, 0),
            num(r.windows.low_after, 2),
            num(r.windows.last, 2),
        );
    }
    out
}
