//! Every array layout shared with JavaScript, gathered into one JSON document. The frame and
//! observation layouts depend on the world's counts: [`schema_json`] is the paper's world,
//! [`schema_json_for`] a given config's (what a run's worker sends its page).
//!
//! ```
//! use maddpg_e::config::Config;
//! let s: serde_json::Value = serde_json::from_str(&maddpg_e::schema::schema_json()).unwrap();
//! assert_eq!(s["frame"]["len"], 35);
//! assert_eq!(s["obs"]["dim"], 18);
//! let mut five = Config::default();
//! five.world.chasers = 5;
//! let s: serde_json::Value = serde_json::from_str(&maddpg_e::schema::schema_json_for(&five)).unwrap();
//! assert_eq!(s["frame"]["entity_kinds"][5], "target");
//! assert_eq!(s["world"]["target"], 5);
//! ```

use serde_json::json;

use crate::config::{Config, PRESETS};
use crate::env::frame::{entity_kinds, frame_len, ENTITY_FIELDS, FRAME_HEADER};
use crate::env::obs::{obs_dim, obs_fields};
use crate::learn::metrics::{ALGORITHM_CODES, EXPERIMENT_CODES, METRIC_COLUMNS};

/// The live emotion preview's fields (play mode), in order.
pub const EMOTION_TERMS: [&str; 9] = [
    "K_joy", "K_sad", "K_fear", "r_sad", "H_change", "H_prev", "H", "E", "C",
];

/// The schema of the paper's world (3 chasers, 2 obstacles).
pub fn schema_json() -> String {
    schema_json_for(&Config::default())
}

/// The schema: frame, observation and metric layouts and world counts for `cfg`'s world, and
/// every preset.
pub fn schema_json_for(cfg: &Config) -> String {
    let team = cfg.team();
    let presets: serde_json::Map<String, serde_json::Value> = PRESETS
        .iter()
        .map(|&p| {
            let cfg = Config::preset(p).expect("every listed preset exists");
            (
                p.to_string(),
                serde_json::to_value(cfg).expect("a config serialises"),
            )
        })
        .collect();
    json!({
        "metrics": {
            "columns": METRIC_COLUMNS,
            "algorithm_codes": ALGORITHM_CODES,
            "experiment_codes": EXPERIMENT_CODES,
        },
        "presets": presets,
        // The opt-in scripted teacher, a patch the page's toggle puts over its overrides.
        "teacher": crate::config::teacher_patch(),
        "emotion_terms": EMOTION_TERMS,
        "sandbox": {
            "inputs": crate::env::emotion::SANDBOX_INPUTS,
            "outputs": crate::env::emotion::SANDBOX_OUTPUTS,
        },
        "frame": {
            "len": frame_len(team),
            "header": FRAME_HEADER,
            "entity_fields": ENTITY_FIELDS,
            "entity_kinds": entity_kinds(team),
        },
        "obs": { "dim": obs_dim(team), "fields": obs_fields(team) },
        "world": {
            "chasers": team.chasers,
            "obstacles": team.obstacles,
            "target": team.target(),
            "max_chasers": crate::env::world::MAX_CHASERS,
            "max_obstacles": crate::env::world::MAX_OBSTACLES,
        },
    })
    .to_string()
}
