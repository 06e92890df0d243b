//! What the emotion module does in a run (issue 30, the map): per 1,000 episodes, the
//! distribution of eq. 14's C (median and 5-95 % range) and the fraction of episodes with
//! E = 1 (eq. 12), read from a run's `episodes.csv`; and the episode from which C is a
//! constant gain, the case in which MADDPG-E is MADDPG learning from a rescaled r_e (eq. 5
//! with r_em = C r_e).
//!
//! ```
//! use maddpg_e::experiments::emotion_blocks::{blocks, blocks_csv, constant_from, parse_blocks_csv};
//! // 2,000 episodes: C swings between 1 and 1.25 in the first thousand, then stays at 1.
//! let c: Vec<f64> = (0..2000).map(|m| if m < 1000 && m % 2 == 0 { 1.25 } else { 1.0 }).collect();
//! let e: Vec<u8> = c.iter().map(|&x| u8::from(x > 1.0)).collect();
//! let b = blocks(&c, &e);
//! assert_eq!(b.len(), 2);
//! assert_eq!((b[0].c_p05, b[0].c_p95, b[0].e_fraction), (1.0, 1.25, 0.5));
//! assert_eq!((b[1].c_median, b[1].e_fraction), (1.0, 0.0));
//! assert_eq!(constant_from(&b), Some(1000));
//! // The CSV reads back to the same blocks (its numbers have four decimals).
//! let runs = vec![("maddpg-e".to_string(), 11, b)];
//! assert_eq!(parse_blocks_csv(&blocks_csv(&runs)).unwrap(), runs);
//! ```

use crate::error::{Error, Result};
use crate::learn::metrics::column;

/// Episodes per block.
pub const BLOCK: usize = 1000;

/// C is a constant gain over blocks whose 5-95 % range is at most this wide.
pub const CONSTANT_WIDTH: f64 = 0.05;

/// One block of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block {
    /// Episodes before the block (0 for the first).
    pub first_episode: usize,
    /// Episodes in the block ([`BLOCK`], fewer in a last one).
    pub episodes: usize,
    pub c_median: f64,
    pub c_p05: f64,
    pub c_p95: f64,
    /// Fraction of the block's episodes with E = 1.
    pub e_fraction: f64,
}

/// The `q` quantile of sorted values, interpolated linearly (numpy's default).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// The blocks of one run's per-episode C and E (a last, shorter block included).
pub fn blocks(c: &[f64], e: &[u8]) -> Vec<Block> {
    c.chunks(BLOCK)
        .zip(e.chunks(BLOCK))
        .enumerate()
        .map(|(k, (cs, es))| {
            let mut s: Vec<f64> = cs.iter().copied().filter(|x| x.is_finite()).collect();
            s.sort_by(f64::total_cmp);
            let q = |p| {
                if s.is_empty() {
                    f64::NAN
                } else {
                    quantile(&s, p)
                }
            };
            Block {
                first_episode: k * BLOCK,
                episodes: cs.len(),
                c_median: q(0.5),
                c_p05: q(0.05),
                c_p95: q(0.95),
                e_fraction: es.iter().filter(|&&x| x == 1).count() as f64 / es.len() as f64,
            }
        })
        .collect()
}

/// The first episode from which every block's 5-95 % range of C is at most
/// [`CONSTANT_WIDTH`] wide (None: C still varies in the last block).
pub fn constant_from(blocks: &[Block]) -> Option<usize> {
    // A block whose range is unknown (NaN) varies.
    let varies = |b: &Block| {
        use std::cmp::Ordering::{Equal, Less};
        !matches!(
            (b.c_p95 - b.c_p05).partial_cmp(&CONSTANT_WIDTH),
            Some(Less | Equal)
        )
    };
    match blocks.iter().rposition(varies) {
        None => blocks.first().map(|b| b.first_episode),
        Some(k) => blocks.get(k + 1).map(|b| b.first_episode),
    }
}

/// Each run's blocks: (algorithm, seed, blocks).
pub type RunBlocks = Vec<(String, u64, Vec<Block>)>;

/// C and E per episode from an `episodes.csv`.
pub fn c_and_e(episodes_csv: &str) -> Result<(Vec<f64>, Vec<u8>)> {
    let rows = crate::experiments::curve::parse_episodes(episodes_csv)?;
    let (ci, ei) = (column("C"), column("E"));
    let (Some(ci), Some(ei)) = (ci, ei) else {
        return Err(Error::Input("episodes.csv has no C or E column".into()));
    };
    Ok((
        rows.iter().map(|r| r[ci]).collect(),
        rows.iter().map(|r| r[ei] as u8).collect(),
    ))
}

/// `emotion-blocks.csv`: one line per (run, block).
pub fn blocks_csv(runs: &[(String, u64, Vec<Block>)]) -> String {
    let mut out = String::from(
        "algorithm,seed,first_episode,episodes,c_median,c_p05,c_p95,e_fraction,constant_from\n",
    );
    for (algo, seed, bs) in runs {
        let from = constant_from(bs).map_or("-".to_string(), |n| n.to_string());
        for b in bs {
            out += &format!(
                "{algo},{seed},{},{},{:.4},{:.4},{:.4},{:.4},{from}\n",
                b.first_episode, b.episodes, b.c_median, b.c_p05, b.c_p95, b.e_fraction
            );
        }
    }
    out
}

/// The section of `summary.md`: per run, when C became a constant gain and its value then, and
/// the fraction of episodes with E = 1.
pub fn blocks_md(runs: &[(String, u64, Vec<Block>)]) -> String {
    let mut out = format!(
        "\n## What the emotion module did\n\nPer run (MADDPG-E), from `emotion-blocks.csv`: C per \
         {BLOCK} episodes (median, 5-95 %), and the first episode from which every block's 5-95 % \
         range is at most {CONSTANT_WIDTH} wide (C a constant gain; `-`: it still varies at the end).\n\n\
         | seed | C constant from | C median, last block | C 5-95 %, last block | E = 1, all episodes | E = 1, last block |\n|---|---|---|---|---|---|\n"
    );
    for (_, seed, bs) in runs {
        let Some(last) = bs.last() else { continue };
        let n: usize = bs.iter().map(|b| b.episodes).sum();
        let all_e = bs
            .iter()
            .map(|b| b.e_fraction * b.episodes as f64)
            .sum::<f64>()
            / n as f64;
        out += &format!(
            "| {seed} | {} | {:.3} | {:.3}-{:.3} | {:.3} | {:.3} |\n",
            constant_from(bs).map_or("-".to_string(), |n| n.to_string()),
            last.c_median,
            last.c_p05,
            last.c_p95,
            all_e,
            last.e_fraction
        );
    }
    out
}

/// The runs of an `emotion-blocks.csv` as [`blocks_csv`] writes it (a clone without the
/// per-episode CSVs summarises from it).
pub fn parse_blocks_csv(text: &str) -> Result<Vec<(String, u64, Vec<Block>)>> {
    let bad = |k: usize| Error::Input(format!("emotion-blocks.csv: line {} does not read", k + 1));
    let mut runs: Vec<(String, u64, Vec<Block>)> = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 9 {
            return Err(bad(k));
        }
        let num = |i: usize| f[i].parse::<f64>().map_err(|_| bad(k));
        let int = |i: usize| f[i].parse::<usize>().map_err(|_| bad(k));
        let seed = f[1].parse::<u64>().map_err(|_| bad(k))?;
        let b = Block {
            first_episode: int(2)?,
            episodes: int(3)?,
            c_median: num(4)?,
            c_p05: num(5)?,
            c_p95: num(6)?,
            e_fraction: num(7)?,
        };
        match runs.last_mut() {
            Some(r) if r.0 == f[0] && r.1 == seed => r.2.push(b),
            _ => runs.push((f[0].to_string(), seed, vec![b])),
        }
    }
    Ok(runs)
}
