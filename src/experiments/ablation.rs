//! The ablation table of docs/RESULTS.md: each arm (a comparison that changes the baseline's
//! config in a field or two) against the baseline's runs of the same algorithm on the same
//! seeds, from the `runs.csv` files alone. Per metric: mean ± sample standard deviation
//! (n - 1), then the difference from the baseline and its size in standard errors of the
//! difference, sqrt(s_a^2 / n_a + s_b^2 / n_b) (Welch's; left out when it is 0, both samples
//! constant).
//!
//! ```
//! use maddpg_e::experiments::ablation::{parse_runs_csv, table_md, Arm};
//! let head = "algorithm,seed,avg_score,avg_search_time,avg_reward_ext,greedy_success\n";
//! let base = parse_runs_csv(&format!("{head}maddpg,1,1,4,0,0\nmaddpg,2,3,2,1,1\n")).unwrap();
//! let arm = Arm {
//!     name: "k0".into(),
//!     change: "--set emotion.k=0".into(),
//!     runs: parse_runs_csv(&format!("{head}maddpg,1,4,1,2,1\nmaddpg,2,4,1,2,1\n")).unwrap(),
//! };
//! let md = table_md("results/base", &base, &[arm]).unwrap();
//! // 4 - 2 = +2, in units of sqrt(2 / 2 + 0) = 1
//! assert!(md.contains("| k0 | `--set emotion.k=0` | MADDPG | 2 | 4.00 ± 0.00 (+2.00, +2.0 SE) |"));
//! ```

use std::collections::BTreeSet;

use serde_json::Value;

use crate::experiments::summary::mean_std;
use crate::{Error, Result};

/// The table's metrics: `runs.csv` column and heading, in the table's order.
pub const METRICS: [(&str, &str); 4] = [
    ("avg_score", "avg score"),
    ("avg_search_time", "search time s"),
    ("avg_reward_ext", "avg reward, extrinsic"),
    ("greedy_success", "greedy success"),
];

/// The greedy success at which a seed counts as learned (fact (c)'s 60 %).
pub const LEARNED: f64 = 0.6;

/// One run's row of `runs.csv`, the columns the table reads.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmRun {
    pub algorithm: String,
    pub seed: u64,
    /// [`METRICS`]' values, in order; NaN where the run has none (no greedy evaluation).
    pub values: [f64; 4],
}

/// One arm: its name, the change it makes (a command-line fragment) and its runs.
#[derive(Clone, Debug)]
pub struct Arm {
    pub name: String,
    pub change: String,
    pub runs: Vec<ArmRun>,
}

/// The rows of a `runs.csv` (by header, so that columns added later do not matter).
pub fn parse_runs_csv(text: &str) -> Result<Vec<ArmRun>> {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| Error::Input("runs.csv is empty".into()))?
        .split(',')
        .collect();
    let col = |name: &str| {
        header.iter().position(|h| *h == name).ok_or_else(|| {
            Error::Input(format!(
                "runs.csv has no column {name} (it has {})",
                header.join(", ")
            ))
        })
    };
    let (ia, is) = (col("algorithm")?, col("seed")?);
    let im: Vec<usize> = METRICS.iter().map(|(c, _)| col(c)).collect::<Result<_>>()?;
    let mut runs = Vec::new();
    for (n, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let row = n + 2;
        let cell = |i: usize| {
            f.get(i).copied().ok_or_else(|| {
                Error::Input(format!(
                    "runs.csv row {row} has {} fields, the header {}",
                    f.len(),
                    header.len()
                ))
            })
        };
        let seed = cell(is)?.parse::<u64>().map_err(|_| {
            Error::Input(format!(
                "runs.csv row {row}: seed {:?} is not a whole number",
                f[is]
            ))
        })?;
        let mut values = [f64::NAN; 4];
        for (v, (&i, (name, _))) in values.iter_mut().zip(im.iter().zip(METRICS)) {
            let s = cell(i)?;
            *v = if s.is_empty() || s == "NaN" {
                f64::NAN
            } else {
                s.parse().map_err(|_| {
                    Error::Input(format!("runs.csv row {row}: {name} {s:?} is not a number"))
                })?
            };
        }
        runs.push(ArmRun {
            algorithm: cell(ia)?.to_string(),
            seed,
            values,
        });
    }
    Ok(runs)
}

/// The fields in which `arm` differs from `base` (two configs as JSON), as `--set key=value`,
/// in the configs' own field order. Whole numbers are written without a fraction (`0`, `-100`).
pub fn config_change(base: &Value, arm: &Value) -> Vec<String> {
    fn leaf(v: &Value) -> String {
        match v {
            Value::String(s) => s.clone(),
            Value::Number(n) => match n.as_f64() {
                Some(x) if x.fract() == 0.0 && x.abs() < 1e15 => format!("{}", x as i64),
                _ => n.to_string(),
            },
            other => other.to_string(),
        }
    }
    fn walk(path: &str, base: Option<&Value>, arm: &Value, out: &mut Vec<String>) {
        match (base, arm) {
            (Some(Value::Object(b)), Value::Object(a)) => {
                for (k, v) in a {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(&p, b.get(k), v, out);
                }
            }
            (Some(b), a) if b == a => {}
            (_, a) => out.push(format!("--set {path}={}", leaf(a))),
        }
    }
    let mut out = Vec::new();
    walk("", Some(base), arm, &mut out);
    out
}

/// `maddpg-e` → `MADDPG-E`: the docs' name of an algorithm.
fn display(algorithm: &str) -> String {
    algorithm.to_uppercase()
}

fn metric(runs: &[&ArmRun], i: usize) -> Vec<f64> {
    runs.iter().map(|r| r.values[i]).collect()
}

/// `m ± s`, then ` (+d, +z SE)` against `base` when given.
fn cell(xs: &[f64], base: Option<&[f64]>) -> String {
    let (m, s) = mean_std(xs);
    let mut out = format!("{m:.2} ± {s:.2}");
    if let Some(b) = base {
        let (mb, sb) = mean_std(b);
        let n = |v: &[f64]| v.iter().filter(|x| !x.is_nan()).count() as f64;
        let d = m - mb;
        let se = (s * s / n(xs) + sb * sb / n(b)).sqrt();
        if se > 0.0 {
            out += &format!(" ({d:+.2}, {:+.1} SE)", d / se);
        } else {
            out += &format!(" ({d:+.2})");
        }
    }
    out
}

/// One table row of `runs` (one algorithm), against `base` (the baseline's same algorithm).
fn row(
    arm: &str,
    change: &str,
    algorithm: &str,
    runs: &[&ArmRun],
    base: Option<&[&ArmRun]>,
) -> String {
    let cells: Vec<String> = (0..METRICS.len())
        .map(|i| cell(&metric(runs, i), base.map(|b| metric(b, i)).as_deref()))
        .collect();
    let greedy: Vec<f64> = metric(runs, 3);
    let learned = greedy.iter().filter(|g| **g >= LEARNED).count();
    let per_seed: Vec<String> = runs
        .iter()
        .map(|r| format!("{}: {:.2}", r.seed, r.values[3]))
        .collect();
    format!(
        "| {arm} | {change} | {} | {} | {} | {learned} / {} | {} |\n",
        display(algorithm),
        runs.len(),
        cells.join(" | "),
        runs.len(),
        per_seed.join(", ")
    )
}

/// The algorithms of `runs` in their order of first appearance.
fn algorithms(runs: &[ArmRun]) -> Vec<String> {
    let mut seen: Vec<String> = Vec::new();
    for r in runs {
        if !seen.contains(&r.algorithm) {
            seen.push(r.algorithm.clone());
        }
    }
    seen
}

/// The table: the baseline's algorithms on the arms' seeds, then each arm's algorithms against
/// the baseline's same algorithm. An arm on a seed or an algorithm the baseline lacks is an error.
pub fn table_md(baseline: &str, base: &[ArmRun], arms: &[Arm]) -> Result<String> {
    let seeds: BTreeSet<u64> = arms
        .iter()
        .flat_map(|a| a.runs.iter().map(|r| r.seed))
        .collect();
    let of = |runs: &'_ [ArmRun], algo: &str| -> Vec<ArmRun> {
        let mut v: Vec<ArmRun> = runs
            .iter()
            .filter(|r| r.algorithm == algo)
            .cloned()
            .collect();
        v.sort_by_key(|r| r.seed);
        v
    };
    let mut md = String::from("| arm | change | algorithm | seeds |");
    for (_, heading) in METRICS {
        md += &format!(" {heading} |");
    }
    md += " seeds >= 60 % greedy | greedy success per seed |\n";
    md += &"|---".repeat(METRICS.len() + 6);
    md += "|\n";
    for algo in algorithms(base) {
        let b: Vec<ArmRun> = of(base, &algo)
            .into_iter()
            .filter(|r| seeds.contains(&r.seed))
            .collect();
        let b: Vec<&ArmRun> = b.iter().collect();
        md += &row("baseline", &format!("none ({baseline})"), &algo, &b, None);
    }
    for arm in arms {
        for algo in algorithms(&arm.runs) {
            let runs = of(&arm.runs, &algo);
            let b = of(base, &algo);
            let b: Vec<&ArmRun> = b
                .iter()
                .filter(|r| runs.iter().any(|a| a.seed == r.seed))
                .collect();
            if b.len() != runs.len() {
                return Err(Error::Input(format!(
                    "arm {} runs {algo} on seeds {:?}; the baseline {baseline} has {algo} on {:?}",
                    arm.name,
                    runs.iter().map(|r| r.seed).collect::<Vec<_>>(),
                    of(base, &algo).iter().map(|r| r.seed).collect::<Vec<_>>()
                )));
            }
            let runs: Vec<&ArmRun> = runs.iter().collect();
            md += &row(
                &arm.name,
                &format!("`{}`", arm.change),
                &algo,
                &runs,
                Some(&b),
            );
        }
    }
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    const HEAD: &str = "algorithm,seed,avg_score,avg_search_time,avg_reward_ext,greedy_success\n";

    #[test]
    fn the_change_is_the_differing_leaves_by_path() {
        let base = json!({"emotion": {"k": 1.0, "rho_min": -1.5}, "task": {"target": "evade"}});
        let arm = json!({"emotion": {"k": 0.0, "rho_min": -100.0}, "task": {"target": "evade"}});
        assert_eq!(
            config_change(&base, &arm),
            ["--set emotion.k=0", "--set emotion.rho_min=-100"]
        );
        assert!(config_change(&base, &base).is_empty());
        let arm = json!({"emotion": {"k": 0.25, "rho_min": -1.5}, "task": {"target": "random"}});
        assert_eq!(
            config_change(&base, &arm),
            ["--set emotion.k=0.25", "--set task.target=random"]
        );
    }

    #[test]
    fn hand_computed_difference_and_standard_error() {
        // baseline 1, 2, 3 (mean 2, s 1); arm 3, 5, 7 (mean 5, s 2):
        // d = 3, SE = sqrt(1/3 + 4/3) = 1.291, z = 2.32
        let base =
            parse_runs_csv(&format!("{HEAD}m,1,1,0,0,1\nm,2,2,0,0,1\nm,3,3,0,0,0.5\n")).unwrap();
        let runs =
            parse_runs_csv(&format!("{HEAD}m,1,3,0,0,1\nm,2,5,0,0,1\nm,3,7,0,0,1\n")).unwrap();
        let arm = Arm {
            name: "a".into(),
            change: "--set x=1".into(),
            runs,
        };
        let md = table_md("b", &base, &[arm]).unwrap();
        let rows: Vec<&str> = md.lines().collect();
        assert_eq!(rows.len(), 4);
        assert!(rows[2].starts_with("| baseline | none (b) | M | 3 | 2.00 ± 1.00 | 0.00 ± 0.00 |"));
        assert!(rows[2].ends_with("| 0.83 ± 0.29 | 2 / 3 | 1: 1.00, 2: 1.00, 3: 0.50 |"));
        // Constant on both sides: no standard error to divide by.
        assert!(rows[3].starts_with(
            "| a | `--set x=1` | M | 3 | 5.00 ± 2.00 (+3.00, +2.3 SE) | 0.00 ± 0.00 (+0.00) |"
        ));
    }

    #[test]
    fn an_arm_on_seeds_the_baseline_lacks_is_named() {
        let base = parse_runs_csv(&format!("{HEAD}m,1,1,0,0,1\n")).unwrap();
        let arm = Arm {
            name: "a".into(),
            change: String::new(),
            runs: parse_runs_csv(&format!("{HEAD}m,1,1,0,0,1\nm,2,1,0,0,1\n")).unwrap(),
        };
        let e = table_md("b", &base, &[arm]).unwrap_err().to_string();
        assert!(
            e.contains("arm a runs m on seeds [1, 2]; the baseline b has m on [1]"),
            "{e}"
        );
    }

    #[test]
    fn bad_rows_are_named_in_words() {
        let e = parse_runs_csv("algorithm,seed\nm,1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("runs.csv has no column avg_score"), "{e}");
        let e = parse_runs_csv(&format!("{HEAD}m,x,1,0,0,1\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("row 2: seed \"x\" is not a whole number"), "{e}");
        let e = parse_runs_csv(&format!("{HEAD}m,1,one,0,0,1\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("row 2: avg_score \"one\" is not a number"),
            "{e}"
        );
        let e = parse_runs_csv(&format!("{HEAD}m,1,1\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("row 2 has 3 fields, the header 6"), "{e}");
    }
}
