//! Every array layout shared with JavaScript, gathered into one JSON document.
//!
//! ```
//! let s: serde_json::Value = serde_json::from_str(&maddpg_e::schema::schema_json()).unwrap();
//! assert_eq!(s["frame"]["len"], 35);
//! assert_eq!(s["obs"]["dim"], 18);
//! ```

use serde_json::json;

use crate::frame::{ENTITY_FIELDS, ENTITY_KINDS, FRAME_HEADER, FRAME_LEN};
use crate::obs::{OBS_DIM, OBS_FIELDS};

/// The schema: frame layout, observation layout, world counts.
pub fn schema_json() -> String {
    json!({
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
