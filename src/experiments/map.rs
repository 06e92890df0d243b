//! Issue 30's map: where does the emotion reward help? One comparison per cell,
//! `results/map-TARGET-REWARD-START` (`make map`), and one index for the page and the docs:
//! per cell, each arm's IQM (with its 95 % interval) of the final greedy success, the average
//! score and the episode of 50 % rolling success, and MADDPG-E's probability of improvement
//! over MADDPG, MADDPG-ICM and the control (MADDPG with r_e counted twice), read from the
//! cell's `field.csv` and `pairs.csv` as `compare --gather` wrote them.
//!
//! ```
//! use maddpg_e::experiments::map::parse_cell;
//! assert_eq!(parse_cell("map-evade-sparse-random"), Some(("evade", "sparse", "random")));
//! assert_eq!(parse_cell("paper-fixed1"), None);
//! ```

use serde_json::{json, Map, Value};

use crate::error::{Error, Result};

/// The map's axes, in the order of `make map`.
pub const TARGETS: [&str; 3] = ["static", "random", "evade"];
pub const REWARDS: [&str; 2] = ["dense", "sparse"];
pub const STARTS: [&str; 2] = ["fixed1", "random"];

/// The arms MADDPG-E is compared with, as `pairs.csv` names them.
pub const OTHERS: [&str; 3] = ["maddpg", "maddpg-icm", "maddpg-2re"];

/// The metrics of the index (as `field.csv` and `pairs.csv` name them).
pub const METRICS: [&str; 3] = ["greedy_success", "avg_score", "episode_to_50"];

/// (target, reward, start) of a folder named `map-TARGET-REWARD-START`.
pub fn parse_cell(folder: &str) -> Option<(&str, &str, &str)> {
    let rest = folder.strip_prefix("map-")?;
    let mut parts = rest.splitn(3, '-');
    let (t, r, s) = (parts.next()?, parts.next()?, parts.next()?);
    (TARGETS.contains(&t) && REWARDS.contains(&r) && STARTS.contains(&s)).then_some((t, r, s))
}

/// A CSV as header -> cell maps, one per line.
fn rows(text: &str, what: &str) -> Result<Vec<Map<String, Value>>> {
    let mut lines = text.lines();
    let head: Vec<&str> = lines
        .next()
        .ok_or_else(|| Error::Input(format!("{what} is empty")))?
        .split(',')
        .collect();
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            if cells.len() != head.len() {
                return Err(Error::Input(format!(
                    "{what}: a line of {} cells",
                    cells.len()
                )));
            }
            Ok(head
                .iter()
                .zip(cells)
                .map(|(h, c)| {
                    let v = c.parse::<f64>().map_or(json!(c), |x| json!(x));
                    (h.to_string(), v)
                })
                .collect())
        })
        .collect()
}

/// One cell of the index from its folder name and its `field.csv` and `pairs.csv`.
pub fn cell_json(folder: &str, field_csv: &str, pairs_csv: &str) -> Result<Value> {
    let (target, reward, start) = parse_cell(folder)
        .ok_or_else(|| Error::Input(format!("{folder} is not named map-TARGET-REWARD-START")))?;
    let mut arms = Map::new();
    for r in rows(field_csv, "field.csv")? {
        let mut a = Map::new();
        a.insert("runs".into(), r["runs"].clone());
        a.insert("censored_50".into(), r["censored_50"].clone());
        for m in METRICS {
            let k = |s: &str| r[&format!("{m}_iqm{s}")].clone();
            a.insert(format!("{m}_iqm"), json!([k(""), k("_lo"), k("_hi")]));
        }
        arms.insert(
            r["algorithm"].as_str().unwrap_or("?").to_string(),
            Value::Object(a),
        );
    }
    let mut pairs = Map::new();
    for r in rows(pairs_csv, "pairs.csv")? {
        let (x, y) = (r["x"].as_str().unwrap_or(""), r["y"].as_str().unwrap_or(""));
        if x != "maddpg-e" || !OTHERS.contains(&y) {
            continue;
        }
        let entry = pairs
            .entry(y.to_string())
            .or_insert_with(|| Value::Object(Map::new()));
        entry[r["metric"].as_str().unwrap_or("?")] =
            json!([r["p"].clone(), r["p_lo"].clone(), r["p_hi"].clone()]);
    }
    Ok(json!({
        "cell": folder.strip_prefix("map-").unwrap_or(folder),
        "target": target,
        "reward": reward,
        "start": start,
        "arms": arms,
        "p_e_over": pairs,
    }))
}

/// What the emotion module did in a cell's MADDPG-E runs (from its `emotion-blocks.csv`): the
/// runs, how many of them end with C a constant gain, the median episode from which it is, the
/// median share of episodes with E = 1, and the range over runs of the last block's median C.
pub fn emotion_json(runs: &crate::experiments::emotion_blocks::RunBlocks) -> Value {
    use crate::experiments::emotion_blocks::constant_from;
    let median = |mut v: Vec<f64>| -> Value {
        v.retain(|x| x.is_finite());
        if v.is_empty() {
            return Value::Null;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        json!(if n % 2 == 1 {
            v[n / 2]
        } else {
            (v[n / 2 - 1] + v[n / 2]) / 2.0
        })
    };
    let from: Vec<f64> = runs
        .iter()
        .filter_map(|r| constant_from(&r.2))
        .map(|n| n as f64)
        .collect();
    let share: Vec<f64> = runs
        .iter()
        .map(|r| {
            let n: usize = r.2.iter().map(|b| b.episodes).sum();
            r.2.iter()
                .map(|b| b.e_fraction * b.episodes as f64)
                .sum::<f64>()
                / n.max(1) as f64
        })
        .collect();
    let last: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.2.last())
        .map(|b| b.c_median)
        .collect();
    let lo = last.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = last.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    json!({
        "runs": runs.len(),
        "constant_runs": from.len(),
        "constant_from_median": median(from),
        "e_share_median": median(share),
        "c_last_median_range": if last.is_empty() { Value::Null } else { json!([lo, hi]) },
    })
}

/// The module's table for docs/RESULTS.md: per cell, what [`emotion_json`] gives.
pub fn emotion_md(index: &Value) -> String {
    let mut out = String::from(
        "| cell | MADDPG-E runs | C a constant gain at the end | from episode (median) | episodes with E = 1 (median) | last block's median C, range over runs |\n|---|---|---|---|---|---|\n",
    );
    let num = |v: &Value, d: usize| v.as_f64().map_or("-".to_string(), |x| format!("{x:.d$}"));
    for c in index["cells"].as_array().into_iter().flatten() {
        let e = &c["emotion"];
        if e.is_null() {
            continue;
        }
        let range = &e["c_last_median_range"];
        out += &format!(
            "| {} | {} | {} | {} | {} | {}-{} |\n",
            c["cell"].as_str().unwrap_or("?"),
            e["runs"],
            e["constant_runs"],
            num(&e["constant_from_median"], 0),
            num(&e["e_share_median"], 3),
            num(&range[0], 3),
            num(&range[1], 3),
        );
    }
    out
}

/// Whether an interval `[p, lo, hi]` excludes 0.5: `1` above, `-1` below, `0` not.
pub fn verdict(p: &Value) -> i32 {
    let (lo, hi) = (p[1].as_f64().unwrap_or(0.5), p[2].as_f64().unwrap_or(0.5));
    if lo > 0.5 {
        1
    } else if hi < 0.5 {
        -1
    } else {
        0
    }
}

/// The index: the axes, the metric the page colours by, and every cell found.
pub fn index_json(cells: Vec<Value>) -> Value {
    json!({
        "targets": TARGETS,
        "rewards": REWARDS,
        "starts": STARTS,
        "metric": "avg_score",
        "cells": cells,
    })
}

/// The map as a markdown table (docs/RESULTS.md): per cell, MADDPG-E's P(E > Y) on `metric`
/// with its interval and whether it excludes 0.5, and each arm's IQM of the final success.
pub fn map_md(index: &Value, metric: &str) -> String {
    let mut out = format!(
        "| cell | runs | IQM greedy success: E / MADDPG / ICM / control | P(E > MADDPG), {metric} | P(E > ICM) | P(E > control) |\n|---|---|---|---|---|---|\n"
    );
    let p = |c: &Value, y: &str| {
        let v = &c["p_e_over"][y][metric];
        let mark = match verdict(v) {
            1 => " (>0.5)",
            -1 => " (<0.5)",
            _ => "",
        };
        format!(
            "{:.2} [{:.2}, {:.2}]{mark}",
            v[0].as_f64().unwrap_or(f64::NAN),
            v[1].as_f64().unwrap_or(f64::NAN),
            v[2].as_f64().unwrap_or(f64::NAN)
        )
    };
    for c in index["cells"].as_array().into_iter().flatten() {
        let iqm = |a: &str| {
            c["arms"][a]["greedy_success_iqm"][0]
                .as_f64()
                .map_or("-".to_string(), |x| format!("{x:.2}"))
        };
        let runs = c["arms"]["maddpg-e"]["runs"].as_f64().unwrap_or(0.0);
        out += &format!(
            "| {} | {runs} | {} / {} / {} / {} | {} | {} | {} |\n",
            c["cell"].as_str().unwrap_or("?"),
            iqm("maddpg-e"),
            iqm("maddpg"),
            iqm("maddpg-icm"),
            iqm("maddpg-2re"),
            p(c, "maddpg"),
            p(c, "maddpg-icm"),
            p(c, "maddpg-2re"),
        );
    }
    out
}
