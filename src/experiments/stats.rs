//! The field's statistics for few seeds (Agarwal et al. 2021, `rliable`; Gorsane et al. 2022,
//! `marl-eval`): the interquartile mean (IQM) and the mean, each with a 95 % percentile
//! bootstrap confidence interval, and the probability of improvement P(X > Y) with its own.
//! One experiment is one task, so rliable's stratified bootstrap is a bootstrap over runs; the
//! probability of improvement resamples X's and Y's runs independently, as rliable's
//! `StratifiedIndependentBootstrap` does. Resamples come from the project's seeded RNG
//! ([`BOOTSTRAP_SEED`]), so a summary is the same every time it is gathered.
//!
//! ```
//! use maddpg_e::experiments::stats::{iqm, probability_of_improvement};
//! // scipy.stats.trim_mean(x, 0.25): of 8 values the lowest 2 and the highest 2 go.
//! assert_eq!(iqm(&[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 100.0]), 3.5);
//! // Mann-Whitney U / (n_x n_y): of the 4 pairs two have x > y and one is a tie (a half).
//! assert_eq!(probability_of_improvement(&[1.0, 3.0], &[1.0, 2.0]), 0.625);
//! ```

use crate::rng::Rng;

/// Bootstrap resamples per interval (the issue asks for at least 10,000).
pub const RESAMPLES: usize = 10_000;
/// The seed of every summary's resamples.
pub const BOOTSTRAP_SEED: u64 = 20_231_119;

/// A point estimate with its 95 % percentile bootstrap interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub point: f64,
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    /// Nothing to estimate from.
    pub const UNKNOWN: Interval = Interval {
        point: f64::NAN,
        lo: f64::NAN,
        hi: f64::NAN,
    };
}

/// The mean; NaN for no values.
pub fn mean(xs: &[f64]) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// The interquartile mean, `scipy.stats.trim_mean(xs, 0.25)`: the mean of the sorted values
/// with `floor(n / 4)` cut from each end.
pub fn iqm(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let cut = v.len() / 4;
    mean(&v[cut..v.len() - cut])
}

/// P(X > Y): the share of pairs (x, y) with x > y, ties counting a half (the Mann-Whitney U
/// statistic over `n_x n_y`; 0.5 when the two are the same values in the same order, as
/// rliable has it).
pub fn probability_of_improvement(x: &[f64], y: &[f64]) -> f64 {
    if x.is_empty() || y.is_empty() {
        return f64::NAN;
    }
    if x == y {
        return 0.5;
    }
    let mut u = 0.0;
    for a in x {
        for b in y {
            u += if a > b {
                1.0
            } else if a == b {
                0.5
            } else {
                0.0
            };
        }
    }
    u / (x.len() * y.len()) as f64
}

/// numpy's `percentile(v, q)` (linear interpolation) of sorted values.
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let pos = q / 100.0 * (sorted.len() - 1) as f64;
    let (i, frac) = (pos.floor() as usize, pos - pos.floor());
    match sorted.get(i + 1) {
        Some(next) => sorted[i] + (next - sorted[i]) * frac,
        None => sorted[i],
    }
}

/// `n` indices drawn with replacement from `0..n`, as values of `xs`.
fn resample(xs: &[f64], rng: &mut Rng, out: &mut Vec<f64>) {
    out.clear();
    out.extend((0..xs.len()).map(|_| xs[rng.below(xs.len())]));
}

fn interval(point: f64, stats: Vec<f64>) -> Interval {
    Interval {
        point,
        lo: percentile(&stats, 2.5),
        hi: percentile(&stats, 97.5),
    }
}

/// `stat` of `reps` resamples of the runs `xs`, sorted: the bootstrap distribution.
pub fn bootstrap_stats(
    xs: &[f64],
    stat: fn(&[f64]) -> f64,
    reps: usize,
    rng: &mut Rng,
) -> Vec<f64> {
    let mut buf = Vec::with_capacity(xs.len());
    let mut stats: Vec<f64> = (0..reps)
        .map(|_| {
            resample(xs, rng, &mut buf);
            stat(&buf)
        })
        .collect();
    stats.sort_by(f64::total_cmp);
    stats
}

/// `stat` of `xs` with its 95 % percentile bootstrap interval over `reps` resamples of the runs.
pub fn bootstrap(xs: &[f64], stat: fn(&[f64]) -> f64, reps: usize, rng: &mut Rng) -> Interval {
    if xs.is_empty() {
        return Interval::UNKNOWN;
    }
    interval(stat(xs), bootstrap_stats(xs, stat, reps, rng))
}

/// P(X > Y) of `reps` independent resamples of X's and Y's runs, sorted.
pub fn improvement_stats(x: &[f64], y: &[f64], reps: usize, rng: &mut Rng) -> Vec<f64> {
    let (mut bx, mut by) = (Vec::new(), Vec::new());
    let mut stats: Vec<f64> = (0..reps)
        .map(|_| {
            resample(x, rng, &mut bx);
            resample(y, rng, &mut by);
            probability_of_improvement(&bx, &by)
        })
        .collect();
    stats.sort_by(f64::total_cmp);
    stats
}

/// P(X > Y) with its 95 % interval, X's and Y's runs resampled independently.
pub fn improvement(x: &[f64], y: &[f64], reps: usize, rng: &mut Rng) -> Interval {
    if x.is_empty() || y.is_empty() {
        return Interval::UNKNOWN;
    }
    interval(
        probability_of_improvement(x, y),
        improvement_stats(x, y, reps, rng),
    )
}
