//! The presets by name: `paper` (Table 2 on the calibrated task), `browser` (what a tab trains)
//! and `touch` (the `browser` preset of the earlier measurements). docs/DESIGN.md's table lists
//! every field they change, and a test holds it to this file.

use super::{ChaserAction, Config, Criterion, DemoPolicy, ObsFrame, ObsTarget};
use crate::error::{Error, Result};

/// The presets, by name: `paper` (Table 2), `browser` (small enough to learn in a tab, what the
/// page trains) and `touch` (the `browser` preset until the task issue, on the target from
/// before the calibration: what the tuning log's earlier measurements ran).
pub const PRESETS: [&str; 3] = ["paper", "browser", "touch"];

/// What a browser tab can train, for the `browser` and `touch` presets: 3,000 episodes, batch
/// 256, a 100k replay, updates every 25 steps from 2,560 transitions on, critic lr 1e-3.
fn tab_sized(c: &mut Config) {
    let t = &mut c.train;
    t.episodes = 3_000;
    t.batch_size = 256;
    t.replay_capacity = 100_000;
    t.update_every = 25;
    t.learning_starts = 256 * 10;
    t.critic_lr = 1e-3;
}

impl Config {
    /// A preset by name (see [`PRESETS`]).
    ///
    /// `browser` is the configuration the task issue kept (docs/TUNING.md, "Teacher"; the tuning
    /// log's "The catcher flag", "Half the noise after the demonstrations" and "A catcher that
    /// waits": each chosen on seeds 1-10, reported once on seeds 11-20). It differs from `paper`
    /// (Table 2, SPEC's observations) where a browser tab needs it ([`tab_sized`], and an actor lr
    /// of 1e-3 against Table 2's 1e-2), and where the calibrated task's learners needed it, each a
    /// deviation in docs/DESIGN.md's design notes: eq. 15 (`contain`) from the first episode, the
    /// chaser's own frame, the target's bearing, a speed action, correlated exploration noise (rho
    /// 0.7) from sigma 0.15 rather than 0.3, 500 episodes of the `wait` script (the catcher stands
    /// off until a holder is in) as demonstrations with a cloning term (weight 10, 128 rows), that
    /// script's labels on every step the actors take (DAgger, weight 100, imitated everywhere) and
    /// the catcher flag in the observation. The task itself, the evading target and eq. 15's
    /// window, is `paper`'s. `touch` is the `browser` preset as it was before: DDPG's learning
    /// rates, MPE's collision test and the target from before the calibration.
    ///
    /// ```
    /// use maddpg_e::config::{Config, Criterion};
    /// let b = Config::preset("browser").unwrap();
    /// assert_eq!(b.task.criterion, Criterion::Contain);
    /// assert_eq!(b.task.evade.lookahead, Config::default().task.evade.lookahead);
    /// assert!(b.task.obs_catcher && b.train.dagger == 100.0 && b.train.noise_start == 0.15);
    /// assert_eq!(b.train.demo_policy, maddpg_e::config::DemoPolicy::Wait);
    /// let t = Config::preset("touch").unwrap();
    /// assert_eq!((t.task.criterion, t.train.episodes), (Criterion::Touch, 3_000));
    /// ```
    pub fn preset(name: &str) -> Result<Config> {
        let mut c = Config::default();
        match name {
            "paper" => {}
            "browser" => {
                tab_sized(&mut c);
                let t = &mut c.train;
                t.actor_lr = 1e-3;
                // the tuning log "The target's bearing and a speed action": noise that lasts about
                // 1 / (1 - rho) = 3 steps, so that a push (braking, a turn) has an effect.
                t.noise_corr = 0.7;
                // the tuning log "Half the noise after the demonstrations": sigma from 0.15, so
                // that the page's rolling success holds past the handover to the actors.
                t.noise_start = 0.15;
                // the tuning log "Demonstrations imitated", "DAgger with the nearest script's
                // labels" and "A catcher that waits": the `wait` script's, so that the catch is the
                // team's.
                t.demo_episodes = 500;
                t.demo_bc = 10.0;
                t.demo_batch = 128;
                t.demo_policy = DemoPolicy::Wait;
                t.demo_q_filter = false;
                t.dagger = 100.0;
                let k = &mut c.task;
                k.criterion = Criterion::Contain;
                k.obs_frame = ObsFrame::Body;
                k.obs_target = ObsTarget::Bearing;
                k.chaser_action = ChaserAction::Speed;
                // the tuning log "The catcher flag": 1 on the chaser nearest the target.
                k.obs_catcher = true;
            }
            "touch" => {
                tab_sized(&mut c);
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
