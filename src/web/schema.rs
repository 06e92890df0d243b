//! Every array layout shared with JavaScript, gathered into one JSON document.
//!
//! ```
//! let s: serde_json::Value = serde_json::from_str(&maddpg_e::schema::schema_json()).unwrap();
//! assert_eq!(s["frame"]["len"], 35);
//! assert_eq!(s["obs"]["dim"], 18);
//! ```

use serde_json::json;

use crate::config::{Config, PRESETS};
use crate::frame::{ENTITY_FIELDS, ENTITY_KINDS, FRAME_HEADER, FRAME_LEN};
use crate::metrics::{ALGORITHM_CODES, EXPERIMENT_CODES, METRIC_COLUMNS};
use crate::obs::{OBS_DIM, OBS_FIELDS};

/// The live emotion preview's fields (play mode), in order.
pub const EMOTION_TERMS: [&str; 9] = [
    "K_joy", "K_sad", "K_fear", "r_sad", "H_change", "H_prev", "H", "E", "C",
];

/// The schema: frame, observation and metric layouts, world counts, and both presets.
pub fn schema_json() -> String {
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
        "emotion_terms": EMOTION_TERMS,
        "sandbox": {
            "inputs": crate::emotion::SANDBOX_INPUTS,
            "outputs": crate::emotion::SANDBOX_OUTPUTS,
        },
        "frame": {
            "len": FRAME_LEN,
            "header": FRAME_HEADER,
            "entity_fields": ENTITY_FIELDS,
            "entity_kinds": ENTITY_KINDS,
        },
        "obs": { "dim": OBS_DIM, "fields": OBS_FIELDS },
        "world": {
            "chasers": crate::world::N_CHASERS,
            "obstacles": crate::world::N_OBSTACLES,
        },
    })
    .to_string()
}
