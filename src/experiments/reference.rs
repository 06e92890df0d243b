//! `reference.json`: a comparison's mean curves per block of 100 episodes with their spread
//! over seeds, small enough to ship with the page, so that a first visit already shows what
//! MADDPG, MADDPG-ICM and MADDPG-E give before anything is trained. It is written by
//! `compare --gather` from the runs' curves, never by hand.
//!
//! ```
//! use maddpg_e::experiments::curve::Curve;
//! use maddpg_e::experiments::reference::{reference_json, COLUMNS};
//! use maddpg_e::experiments::summary::Series;
//! let empty = Curve::default();
//! let json = reference_json("fixed1", "maddpg-e compare ...", &[Series { algorithm: "maddpg", curves: vec![&empty] }]);
//! let v: serde_json::Value = serde_json::from_str(&json).unwrap();
//! assert_eq!(v["algorithms"]["maddpg"]["seeds"], 1);
//! assert_eq!(COLUMNS[0], "return_total");
//! ```

use serde_json::{json, Map, Value};

use crate::experiments::summary::{band, Series};

/// The columns a reference carries (block means; `score` / 5 is the success rate).
pub const COLUMNS: [&str; 6] = ["return_total", "return_ext", "score", "H", "E", "C"];

/// Rounds to 4 significant digits: the file ships with the page, and the charts need no more.
fn short(x: f64) -> Value {
    if !x.is_finite() {
        return Value::Null;
    }
    let v: f64 = format!("{x:.4e}")
        .parse()
        .expect("a formatted float parses");
    json!(v)
}

/// The reference of one experiment: per algorithm its seeds' curves.
pub fn reference_json(experiment: &str, source: &str, runs: &[Series]) -> String {
    let mut algos = Map::new();
    for Series {
        algorithm: name,
        curves,
    } in runs
    {
        let mut cols = Map::new();
        let mut episodes = Vec::new();
        for col in COLUMNS {
            let b = band(curves, col);
            episodes = b.iter().map(|p| json!(p.0)).collect();
            cols.insert(
                col.to_string(),
                json!({
                    "mean": b.iter().map(|p| short(p.1)).collect::<Vec<_>>(),
                    "std": b.iter().map(|p| short(p.2)).collect::<Vec<_>>(),
                }),
            );
        }
        algos.insert(
            name.to_string(),
            json!({ "seeds": curves.len(), "episode": episodes, "columns": cols }),
        );
    }
    json!({
        "experiment": experiment,
        "source": source,
        "block": crate::experiments::curve::BLOCK,
        "algorithms": algos,
    })
    .to_string()
}
