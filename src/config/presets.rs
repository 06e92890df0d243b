//! The presets by name: `paper` (Table 2 on the calibrated task), `browser` (what a tab trains)
//! and `touch` (the `browser` preset of the earlier measurements). docs/DESIGN.md's table lists
//! every field they change, and a test holds it to this file.

use super::{Config, Criterion, ObsFrame, ObsTarget};
use crate::error::{Error, Result};

/// The presets, by name: `paper` (Table 2), `browser` (small enough to learn in a tab, what the
/// page trains) and `touch` (the `browser` preset until the task issue, on the target from
/// before the calibration: what the tuning log's earlier measurements ran).
pub const PRESETS: [&str; 3] = ["paper", "browser", "touch"];

/// What a browser tab can train, for the `browser` (10,000 episodes) and `touch` (3,000)
/// presets: `episodes`, batch 256, a 100k replay, updates every 25 steps from 2,560
/// transitions on, critic lr 1e-3.
fn tab_sized(c: &mut Config, episodes: usize) {
    let t = &mut c.train;
    t.episodes = episodes;
    t.batch_size = 256;
    t.replay_capacity = 100_000;
    t.update_every = 25;
    t.learning_starts = 256 * 10;
    t.critic_lr = 1e-3;
}

/// The opt-in scripted teacher (not in the paper; docs/DESIGN.md, "The opt-in teacher"): the
/// `wait` script plays the first 500 episodes as demonstrations, a cloning term of weight 10 on
/// 128 of them joins every batch, and the script labels every step the actors take (DAgger,
/// weight 100), imitated everywhere. The values the `browser` preset had until issue 29 (tuning
/// log "Demonstrations imitated", "DAgger with the nearest script's labels", "A catcher that
/// waits"); as JSON, a patch over any config (`train --teacher`, the page's toggle).
pub fn teacher_patch() -> serde_json::Value {
    serde_json::json!({"train": {
        "demo_episodes": 500,
        "demo_bc": 10.0,
        "demo_batch": 128,
        "demo_policy": "wait",
        "demo_q_filter": false,
        "dagger": 100.0,
    }})
}

impl Config {
    /// This config with the opt-in teacher of [`teacher_patch`] over it, validated.
    pub fn with_teacher(&self) -> Result<Config> {
        self.merge_json(&teacher_patch().to_string())
    }

    /// Whether a scripted teacher is on: demonstrations, their cloning, or DAgger's labels.
    pub fn has_teacher(&self) -> bool {
        let t = &self.train;
        t.demo_episodes > 0 || t.demo_bc > 0.0 || t.dagger > 0.0
    }

    /// A preset by name (see [`PRESETS`]).
    ///
    /// No preset has a scripted teacher: it is the opt-in [`Config::with_teacher`].
    ///
    /// `paper` is Table 2 on the task issue 29 calibrated on plain MADDPG (docs/DESIGN.md's
    /// table: the chaser's own frame and the target's bearing, radii that agree with Table 3,
    /// r3's lambda 0.001, an update round every 25 steps). `browser` is that task and interface
    /// at what a tab can train ([`tab_sized`], 10,000 episodes, an actor lr of 1e-3 against
    /// Table 2's 1e-2). `touch` is the `browser` preset of the earlier measurements: SPEC's
    /// interface and radii, DDPG's learning rates, MPE's collision test and the target from
    /// before the calibration.
    ///
    /// ```
    /// use maddpg_e::config::{Config, Criterion};
    /// let b = Config::preset("browser").unwrap();
    /// assert_eq!(b.task.criterion, Criterion::Contain);
    /// assert_eq!(b.task.evade.lookahead, Config::default().task.evade.lookahead);
    /// assert_eq!((b.train.episodes, b.train.batch_size), (10_000, 256));
    /// let p = Config::preset("paper").unwrap();
    /// assert_eq!((b.task, b.world, b.reward), (p.task, p.world, p.reward));
    /// // No preset has a teacher: it is an opt-in (`Config::with_teacher`).
    /// assert_eq!((b.train.demo_episodes, b.train.dagger), (0, 0.0));
    /// let taught = b.with_teacher().unwrap();
    /// assert_eq!(taught.train.demo_policy, maddpg_e::config::DemoPolicy::Wait);
    /// let t = Config::preset("touch").unwrap();
    /// assert_eq!((t.task.criterion, t.train.episodes), (Criterion::Touch, 3_000));
    /// ```
    pub fn preset(name: &str) -> Result<Config> {
        let mut c = Config::default();
        match name {
            "paper" => {
                // The interface ladder (docs/TUNING.md): on eq. 4 with MPE's touch test, plain
                // MADDPG learns with the chaser's own frame and the target's bearing together
                // (greedy 96-100 % on tuning seeds 1-3, 10,000 episodes) and with neither alone
                // nor with SPEC's world-frame offsets (46-62 %, where `still` gets 54 %):
                // the turn is then the sign of one input. Eq. 4's acceleration action stays.
                c.task.obs_frame = ObsFrame::Body;
                c.task.obs_target = ObsTarget::Bearing;
                // Radii under which Table 3's starts agree with eq. 15 (docs/DESIGN.md, "Radii"):
                // MPE's put fixed2's chasers 2 and 3 inside an obstacle (0.250 and 0.252 from
                // its centre, under R_i + R_o = 0.275) and give eq. 15 a window R_i - R_t of
                // 0.025, a quarter of a step at top speed, which no tuning seed's MADDPG hit
                // (docs/TUNING.md, "Eq. 15's landing"). R_i + R_o = 0.24, R_i - R_t = 0.10.
                c.world.chaser.radius = 0.12;
                c.world.target.radius = 0.02;
                c.world.obstacle_radius = 0.12;
                // r3's lambda, which the paper does not give (SPEC's 0.1 is a guess): at 0.1 a
                // team that closes in together pays more for crowding than standing costs
                // (greedy -131 per episode against -6, random starts), and every tuning seed's
                // MADDPG learned to stand; at 0.001 closing in pays (docs/TUNING.md, "Rung (iv)").
                c.reward.lambda = 0.001;
                // Four times Table 2's update ratio, which the paper does not give (SPEC's 100
                // steps is openai/maddpg's): at 100 plain MADDPG's average score on random
                // starts reached 2.0 on 2 of 7 tuning seeds, at 25 on 10 of 10 (2.78-3.44), and
                // both fixed starts on 10 of 10 (docs/TUNING.md, "The update ratio at the
                // paper's scale"). A random-start run takes 2.5-4.5 times as long.
                c.train.update_every = 25;
            }
            "browser" => {
                // The `paper` task and interface at a tab's batch and update ratio (docs/TUNING.md,
                // "The calibration's facts"): plain MADDPG's greedy success on tuning seeds 1-10,
                // 10,000 episodes, >= 60 % on fixed1 on 9 of 10 and >= 50 % on random starts on
                // 10 of 10, about half a minute a run natively.
                c = Config::preset("paper")?;
                tab_sized(&mut c, 10_000);
                c.train.actor_lr = 1e-3;
            }
            "touch" => {
                tab_sized(&mut c, 3_000);
                // DDPG's learning rates (Lillicrap et al. 2016: actor 1e-4, critic 1e-3; with
                // 1e-3 for both, one seed in three collapsed), MPE's collision test as the search
                // criterion, and the target that runs whatever the chasers do (tuning log "A task
                // that needs the team").
                c.train.actor_lr = 1e-4;
                c.task.criterion = Criterion::Touch;
                let e = &mut c.task.evade;
                e.lookahead = 0.3;
                e.clearance = 0.0;
                e.turn_brake = 0.0;
            }
            other => {
                return Err(Error::Config(format!(
                    "preset = {other} is not one of {}",
                    PRESETS.join(", ")
                )))
            }
        }
        Ok(c)
    }
}
