//! Changes to a config: JSON texts and `key.path=value` assignments, merged in order, with the
//! retired probe options taken out.

use crate::error::{from_json_with_path, Error, Result};

/// Changes to a config gathered from JSON texts and `key.path=value` assignments, later ones
/// over earlier ones, and made at once by [`Config::apply`] (the command line's `--config`,
/// flags and `--set`s).
///
/// ```
/// use maddpg_e::config::{Config, ConfigPatch};
/// let mut p = ConfigPatch::default();
/// // In this order each change alone would be refused (more demonstrations than episodes).
/// p.set("train.demo_episodes=200").unwrap();
/// p.set("train.episodes=300").unwrap();
/// let base = Config::default().set("train.episodes=100").unwrap();
/// let c = base.apply(&p).unwrap();
/// assert_eq!((c.train.episodes, c.train.demo_episodes), (300, 200));
/// ```
#[derive(Clone, Debug, Default)]
pub struct ConfigPatch(pub(super) serde_json::Value);

impl ConfigPatch {
    /// Adds the fields named in `text` (JSON); refused if it is not JSON, with serde's words.
    pub fn json(&mut self, text: &str) -> Result<()> {
        let patch: serde_json::Value = from_json_with_path(text, Error::Config)?;
        self.add(patch)
    }

    /// Adds one `key.path=value` assignment (see [`Config::set`]).
    pub fn set(&mut self, assignment: &str) -> Result<()> {
        let (path, value) = assignment
            .split_once('=')
            .ok_or_else(|| Error::Config(format!("--set {assignment}: expected key.path=value")))?;
        let path = path.trim();
        if path.is_empty() || path.split('.').any(|k| k.is_empty()) {
            return Err(Error::Config(format!(
                "--set {assignment}: `{path}` is not a field path like task.criterion"
            )));
        }
        let value: serde_json::Value = serde_json::from_str(value.trim())
            .unwrap_or_else(|_| serde_json::Value::String(value.trim().to_string()));
        let mut patch = value;
        for key in path.rsplit('.') {
            patch =
                serde_json::Value::Object(serde_json::Map::from_iter([(key.to_string(), patch)]));
        }
        self.add(patch)
    }

    fn add(&mut self, mut patch: serde_json::Value) -> Result<()> {
        retire(&mut patch)?;
        // A field's former name merges as the field (see `IcmConfig::fast`).
        if let Some(icm) = patch
            .pointer_mut("/train/icm")
            .and_then(|v| v.as_object_mut())
        {
            if let Some(v) = icm.remove("fast_bonus") {
                icm.entry("fast").or_insert(v);
            }
        }
        if self.0.is_null() {
            self.0 = patch;
        } else {
            merge(&mut self.0, patch);
        }
        Ok(())
    }
}

/// Options that only tuning probes used (docs/TUNING.md), removed with their code, and the value
/// every other run had, under which they changed nothing. A config that still names one (an
/// earlier `config.json`, checkpoint or model) reads as before where it holds that value.
const RETIRED: [(&str, f64); 10] = [
    ("train.n_step", 1.0),
    ("train.twin_critics", 0.0),
    ("train.target_noise", 0.0),
    ("train.target_noise_clip", 0.5),
    ("train.policy_delay", 1.0),
    ("train.demo_noise", 1.0),
    ("train.penalty_ramp", 0.0),
    ("train.success_ramp", 0.0),
    ("train.approach_shaping", 0.0),
    ("reward.distance_floor", 0.0),
];

/// Takes the retired options out of `patch`; any other value than their neutral one is refused
/// in words.
fn retire(patch: &mut serde_json::Value) -> Result<()> {
    for (path, neutral) in RETIRED {
        let (section, field) = path.split_once('.').expect("a two-part path");
        let Some(obj) = patch.get_mut(section).and_then(|v| v.as_object_mut()) else {
            continue;
        };
        if let Some(v) = obj.remove(field) {
            let value = v.as_f64().or(v.as_bool().map(|b| b as u8 as f64));
            if value != Some(neutral) {
                return Err(Error::Config(format!(
                    "{path} = {v} is no longer an option (a tuning probe's, removed: docs/TUNING.md); \
                     only its neutral value {neutral} is accepted"
                )));
            }
        }
    }
    Ok(())
}

/// Deep-merges `patch` into `base`: objects field by field, anything else replaced.
pub(super) fn merge(base: &mut serde_json::Value, patch: serde_json::Value) {
    match (base, patch) {
        (serde_json::Value::Object(b), serde_json::Value::Object(p)) => {
            for (k, v) in p {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, p) => *b = p,
    }
}
