//! `curve.csv`: the means of every metric column per block of [`BLOCK`] episodes, small enough
//! to commit (a 30,000-episode run gives 300 rows) and enough to rebuild every summary figure.
//!
//! A row is `first_episode, last_episode, episodes` and then the mean of each of
//! [`METRIC_COLUMNS`] but `episode` over the block (`algorithm` and `experiment` by name;
//! NaN cells, such as losses before the first update, are left out of a mean, which is NaN
//! only when the whole block is). Numbers are written in Rust's shortest round-trip form, so a
//! curve read back is bit-identical to the one written.
//!
//! ```
//! use maddpg_e::experiments::curve::{Curve, BLOCK};
//! use maddpg_e::metrics::METRIC_COLUMNS;
//! let rows: Vec<[f64; METRIC_COLUMNS.len()]> = (1..=250)
//!     .map(|e| { let mut r = [0.0; METRIC_COLUMNS.len()]; r[0] = e as f64; r[6] = 5.0; r })
//!     .collect();
//! let c = Curve::from_rows(&rows);
//! assert_eq!(c.blocks.len(), 3); // 100 + 100 + 50
//! assert_eq!(c.blocks[2].episodes, 250 - 2 * BLOCK);
//! assert_eq!(Curve::parse(&c.to_csv()).unwrap(), c);
//! ```

use crate::error::{Error, Result};
use crate::learn::metrics::{
    column, ALGORITHM_CODES, COLUMNS_V1, EXPERIMENT_CODES, METRIC_COLUMNS,
};

/// Episodes per block.
pub const BLOCK: usize = 100;

const NCOL: usize = METRIC_COLUMNS.len();

/// One block's means.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    pub first_episode: usize,
    pub last_episode: usize,
    pub episodes: usize,
    /// Means in [`METRIC_COLUMNS`] order (`episode`: the mean episode number; `algorithm` and
    /// `experiment`: their codes).
    pub means: [f64; NCOL],
}

impl Block {
    /// The block's mean of a column by name.
    pub fn get(&self, name: &str) -> f64 {
        self.means[column(name).expect("a metric column")]
    }
}

/// A run's curve.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Curve {
    pub blocks: Vec<Block>,
}

fn nan_mean(xs: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for x in xs.filter(|x| !x.is_nan()) {
        s += x;
        n += 1;
    }
    if n == 0 {
        f64::NAN
    } else {
        s / n as f64
    }
}

impl Curve {
    /// The curve of numeric metric rows ([`crate::learn::metrics::MetricRow::numeric`]), in episode
    /// order.
    pub fn from_rows(rows: &[[f64; NCOL]]) -> Curve {
        let blocks = rows
            .chunks(BLOCK)
            .map(|chunk| Block {
                first_episode: chunk[0][0] as usize,
                last_episode: chunk[chunk.len() - 1][0] as usize,
                episodes: chunk.len(),
                means: std::array::from_fn(|k| nan_mean(chunk.iter().map(|r| r[k]))),
            })
            .collect();
        Curve { blocks }
    }

    /// Episodes covered.
    pub fn episodes(&self) -> usize {
        self.blocks.iter().map(|b| b.episodes).sum()
    }

    /// The header line (no newline).
    pub fn header() -> String {
        Curve::header_of(NCOL)
    }

    /// The header of a file with the first `ncol` metric columns.
    fn header_of(ncol: usize) -> String {
        let mut h = vec!["first_episode", "last_episode", "episodes"];
        h.extend(METRIC_COLUMNS.iter().take(ncol).skip(1));
        h.join(",")
    }

    /// The curve as CSV text, header included.
    pub fn to_csv(&self) -> String {
        let mut out = Curve::header() + "\n";
        for b in &self.blocks {
            let mut cells = vec![
                b.first_episode.to_string(),
                b.last_episode.to_string(),
                b.episodes.to_string(),
            ];
            for (k, x) in b.means.iter().enumerate().skip(1) {
                cells.push(match METRIC_COLUMNS[k] {
                    "algorithm" => ALGORITHM_CODES[*x as usize].to_string(),
                    "experiment" => EXPERIMENT_CODES[*x as usize].to_string(),
                    _ => format!("{x}"),
                });
            }
            out += &cells.join(",");
            out.push('\n');
        }
        out
    }

    /// Reads CSV text written by [`Curve::to_csv`], or by a version from before the diagnostic
    /// columns (those read as NaN).
    pub fn parse(text: &str) -> Result<Curve> {
        let mut lines = text.lines();
        let ncol = known_columns(lines.next(), Curve::header_of).ok_or_else(|| {
            Error::Input("curve.csv: the header is not the one this version writes".into())
        })?;
        let mut blocks = Vec::new();
        for (i, line) in lines.enumerate() {
            let bad = |what: &str| Error::Input(format!("curve.csv line {}: {what}", i + 2));
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != ncol + 2 {
                return Err(bad(&format!(
                    "{} cells, expected {}",
                    cells.len(),
                    ncol + 2
                )));
            }
            let int = |s: &str| {
                s.parse::<usize>()
                    .map_err(|_| bad(&format!("{s} is not a count")))
            };
            let (first, last, n) = (int(cells[0])?, int(cells[1])?, int(cells[2])?);
            let mut means = [f64::NAN; NCOL];
            means[0] = (first + last) as f64 / 2.0;
            for k in 1..ncol {
                means[k] = metric_cell(k, cells[k + 2]).map_err(|w| bad(&w))?;
            }
            blocks.push(Block {
                first_episode: first,
                last_episode: last,
                episodes: n,
                means,
            });
        }
        Ok(Curve { blocks })
    }
}

fn code(names: &[&str], s: &str) -> Option<f64> {
    names.iter().position(|n| *n == s).map(|k| k as f64)
}

/// Column `k`'s cell as a number: `algorithm` and `experiment` by their codes; the error says
/// what the cell is not.
fn metric_cell(k: usize, s: &str) -> std::result::Result<f64, String> {
    let named = |codes: &[&str]| {
        code(codes, s).ok_or_else(|| format!("{s} is not one of {}", codes.join(", ")))
    };
    match METRIC_COLUMNS[k] {
        "algorithm" => named(&ALGORITHM_CODES),
        "experiment" => named(&EXPERIMENT_CODES),
        _ => s.parse().map_err(|_| format!("{s} is not a number")),
    }
}

/// How many metric columns a file whose first line is `head` holds: this version's, or those
/// of a version from before the diagnostics; `header_of(n)` is the header with `n` columns.
fn known_columns(head: Option<&str>, header_of: impl Fn(usize) -> String) -> Option<usize> {
    [NCOL, COLUMNS_V1]
        .into_iter()
        .find(|&n| head == Some(header_of(n).as_str()))
}

/// Reads `episodes.csv` text into numeric rows (as [`crate::learn::metrics::MetricRow::numeric`]).
pub fn parse_episodes(text: &str) -> Result<Vec<[f64; NCOL]>> {
    let mut lines = text.lines();
    let ncol = known_columns(lines.next(), |n| METRIC_COLUMNS[..n].join(",")).ok_or_else(|| {
        Error::Input("episodes.csv: the header is not the one this version writes".into())
    })?;
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let bad = |what: &str| Error::Input(format!("episodes.csv line {}: {what}", i + 2));
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != ncol {
            return Err(bad(&format!("{} cells, expected {ncol}", cells.len())));
        }
        let mut r = [f64::NAN; NCOL];
        for (k, s) in cells.iter().enumerate() {
            r[k] = metric_cell(k, s).map_err(|w| bad(&w))?;
        }
        rows.push(r);
    }
    Ok(rows)
}
