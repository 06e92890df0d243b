//! Every hyperparameter of the project, in one tree of serde structs.
//!
//! Each field's doc says what it is and where its default comes from (the paper's Table 2, its
//! equations, MPE's simple_tag, or `SPEC.md` where the paper is silent). A config is read from
//! JSON, where any subset of fields may be given; unknown fields, wrong types and values out of
//! range are refused with a message that names the field:
//!
//! ```
//! use maddpg_e::config::Config;
//! let err = Config::from_json(r#"{"emotion": {"phi": 1.5}}"#).unwrap_err();
//! assert!(err.to_string().contains("emotion.phi = 1.5 is outside [0, 1]"));
//! let err = Config::from_json(r#"{"world": {"dynamcs": "mpe"}}"#).unwrap_err();
//! assert!(err.to_string().contains("world.dynamcs: unknown field `dynamcs`"));
//! ```

use serde::{Deserialize, Serialize};

/// The whole configuration: the world, the task on it, its rewards, the emotion module and
/// the learners. `Default` is the `paper` preset.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    pub world: WorldConfig,
    pub task: TaskConfig,
    pub reward: RewardConfig,
    pub emotion: EmotionConfig,
    pub train: TrainConfig,
}

mod check;
mod emotion;
mod patch;
mod presets;
mod task;
mod train;
mod world;

pub use emotion::{EmotionConfig, Timing};
pub use patch::ConfigPatch;
pub use presets::{teacher_patch, PRESETS};
pub use task::{
    ChaserAction, Criterion, EvadeConfig, ObsFrame, ObsTarget, RewardConfig, RewardMode, Start,
    TargetBehaviour, TaskConfig,
};
pub use train::{Algorithm, DemoPolicy, Engine, IcmConfig, TrainConfig};
pub use world::{
    BodySpec, Dynamics, MpeConfig, Team, WorldConfig, MAX_CHASERS, MAX_ENTITIES, MAX_MOVERS,
    MAX_OBSTACLES,
};

use crate::error::{from_json_with_path, Error, Result};
use check::Check;
use patch::merge;

impl Config {
    /// The world's counts and the observation's layout (`task.obs_catcher`): what every array
    /// sized by the observation is made for.
    pub fn team(&self) -> Team {
        Team {
            obs_catcher: self.task.obs_catcher,
            ..self.world.counts()
        }
    }

    /// Reads a config from JSON over the defaults (the `paper` preset), then validates it.
    pub fn from_json(text: &str) -> Result<Config> {
        Config::default().merge_json(text)
    }

    /// This config with the fields named in `text` (JSON) replaced, then validated. Unknown
    /// fields and wrong types are refused with their path.
    pub fn merge_json(&self, text: &str) -> Result<Config> {
        let mut patch = ConfigPatch::default();
        patch.json(text)?;
        self.apply(&patch)
    }

    /// This config with one field replaced, from a command line's `key.path=value`
    /// (`task.criterion=contain`, `train.batch_size=256`). The value is read as JSON when it is
    /// JSON (numbers, booleans) and as a string otherwise; the result is validated.
    ///
    /// ```
    /// use maddpg_e::config::Config;
    /// let c = Config::default().set("train.batch_size=256").unwrap();
    /// assert_eq!(c.train.batch_size, 256);
    /// let err = Config::default().set("train.batch_sise=256").unwrap_err().to_string();
    /// assert!(err.contains("train.batch_sise: unknown field"), "{err}");
    /// let err = Config::default().set("emotion.k=2").unwrap_err().to_string();
    /// assert!(err.contains("emotion.k = 2 is outside [0, 1]"), "{err}");
    /// ```
    pub fn set(&self, assignment: &str) -> Result<Config> {
        let mut patch = ConfigPatch::default();
        patch.set(assignment)?;
        self.apply(&patch)
    }

    /// This config with every change of `patch` made, validated once at the end: fields that
    /// bound each other (`train.episodes` and `train.demo_episodes`) may come in any order.
    pub fn apply(&self, patch: &ConfigPatch) -> Result<Config> {
        let mut base = serde_json::to_value(self).expect("a config serialises");
        if !patch.0.is_null() {
            merge(&mut base, patch.0.clone());
        }
        let cfg: Config = from_json_with_path(&base.to_string(), Error::Config)?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// The config as pretty JSON, every field written out.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a config serialises")
    }

    /// Checks every range; the error lists each offending field.
    pub fn validate(&self) -> Result<()> {
        let mut c = Check::default();
        self.check_into(&mut c);
        c.finish()
    }
}
