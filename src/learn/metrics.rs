//! One row per finished episode (SPEC 5): the column names, defined once, and the row.
//!
//! The same columns go to `episodes.csv` and, as numbers, to JavaScript (a `Float32Array` of
//! [`METRIC_COLUMNS`]`.len()` floats per row; `algorithm` and `experiment` as indices into
//! [`ALGORITHM_CODES`] and [`EXPERIMENT_CODES`]).
//!
//! ```
//! use maddpg_e::metrics::{column, METRIC_COLUMNS};
//! assert_eq!(METRIC_COLUMNS[0], "episode");
//! assert_eq!(column("C"), Some(18));
//! ```

use crate::config::{Algorithm, Start};

/// The columns, in order.
pub const METRIC_COLUMNS: [&str; 30] = [
    "episode",
    "algorithm",
    "experiment",
    "seed",
    "return_total",
    "return_ext",
    "score",
    "search_time",
    "steps",
    "collisions",
    "K_joy",
    "K_sad",
    "K_fear",
    "r_sad",
    "H_change",
    "H",
    "E",
    "C_raw",
    "C",
    "intrinsic_mean",
    "critic_loss",
    "actor_loss",
    "icm_loss",
    "noise_sigma",
    "closest",
    "blocked",
    "q_mean",
    "reward_abs",
    "critic_grad",
    "actor_grad",
];

/// How many leading columns files from before the diagnostics (`closest` onwards) have; they
/// read with the later columns as NaN.
pub const COLUMNS_V1: usize = 24;

/// `algorithm` column values, by code.
pub const ALGORITHM_CODES: [&str; 3] = ["maddpg", "maddpg-icm", "maddpg-e"];
/// `experiment` column values, by code.
pub const EXPERIMENT_CODES: [&str; 3] = ["fixed1", "fixed2", "random"];

/// Index of a column.
pub fn column(name: &str) -> Option<usize> {
    METRIC_COLUMNS.iter().position(|&c| c == name)
}

/// One finished episode.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricRow {
    /// From 1.
    pub episode: usize,
    pub algorithm: Algorithm,
    pub experiment: Start,
    pub seed: u64,
    /// Sum over steps of the team reward R(t), intrinsic terms included.
    pub return_total: f64,
    /// The same without intrinsic terms: the fair comparison between algorithms.
    pub return_ext: f64,
    /// The paper's score: 5 if the target was searched, else 0.
    pub score: f64,
    /// Steps to success times dt, or T dt when not found.
    pub search_time: f64,
    pub steps: usize,
    /// Chaser-steps in collision.
    pub collisions: usize,
    pub k_joy: usize,
    pub k_sad: usize,
    pub k_fear: usize,
    pub r_sad: f64,
    pub h_change: f64,
    pub h: f64,
    pub e: u8,
    pub c_raw: f64,
    pub c: f64,
    /// Mean intrinsic reward per step (team mean): C r_e for MADDPG-E, the ICM bonus for ICM.
    pub intrinsic_mean: f64,
    /// Mean losses over this episode's update rounds (NaN: no update ran).
    pub critic_loss: f64,
    pub actor_loss: f64,
    pub icm_loss: f64,
    pub noise_sigma: f64,
    /// The closest any chaser came to the target in the episode.
    pub closest: f64,
    /// Chaser-steps inside eq. 15's window but overlapping a teammate or an obstacle.
    pub blocked: usize,
    /// Mean over this episode's update rounds of the critics' mean Q(o, a) on the batch.
    pub q_mean: f64,
    /// ... of the batch's mean |reward| (the scale C puts on the critics' targets).
    pub reward_abs: f64,
    /// ... of the critics' and the actors' gradient norms before clipping.
    pub critic_grad: f64,
    pub actor_grad: f64,
}

impl MetricRow {
    /// Every column as a number, in [`METRIC_COLUMNS`] order.
    pub fn numeric(&self) -> [f64; METRIC_COLUMNS.len()] {
        let alg = ALGORITHM_CODES
            .iter()
            .position(|&a| a == self.algorithm.name())
            .unwrap_or(0);
        let exp = EXPERIMENT_CODES
            .iter()
            .position(|&e| e == self.experiment.name())
            .unwrap_or(0);
        [
            self.episode as f64,
            alg as f64,
            exp as f64,
            self.seed as f64,
            self.return_total,
            self.return_ext,
            self.score,
            self.search_time,
            self.steps as f64,
            self.collisions as f64,
            self.k_joy as f64,
            self.k_sad as f64,
            self.k_fear as f64,
            self.r_sad,
            self.h_change,
            self.h,
            self.e as f64,
            self.c_raw,
            self.c,
            self.intrinsic_mean,
            self.critic_loss,
            self.actor_loss,
            self.icm_loss,
            self.noise_sigma,
            self.closest,
            self.blocked as f64,
            self.q_mean,
            self.reward_abs,
            self.critic_grad,
            self.actor_grad,
        ]
    }

    /// One CSV line (no newline): names for `algorithm` and `experiment`, numbers elsewhere.
    pub fn csv_line(&self) -> String {
        let v = self.numeric();
        let mut cells: Vec<String> = Vec::with_capacity(v.len());
        for (k, x) in v.iter().enumerate() {
            cells.push(match METRIC_COLUMNS[k] {
                "algorithm" => self.algorithm.name().to_string(),
                "experiment" => self.experiment.name().to_string(),
                "episode" | "seed" | "steps" | "collisions" | "K_joy" | "K_sad" | "K_fear"
                | "E" | "blocked" => {
                    format!("{}", *x as u64)
                }
                _ => format!("{x}"),
            });
        }
        cells.join(",")
    }
}

/// The CSV header line (no newline).
pub fn csv_header() -> String {
    METRIC_COLUMNS.join(",")
}
