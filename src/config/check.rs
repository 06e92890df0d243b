//! Validation: every range and every constraint between fields, collected so that one message
//! names each offending field with its value and the allowed range.

use super::{BodySpec, ChaserAction, Config, Dynamics, Engine, Start};
use crate::error::{Error, Result};

/// Collects every out-of-range value, so one message lists them all.
#[derive(Default)]
pub(crate) struct Check {
    errors: Vec<String>,
}

impl Check {
    /// `lo <= v <= hi`, or with `open_lo`, `lo < v <= hi`.
    pub(crate) fn range(&mut self, name: &str, v: f64, lo: f64, hi: f64, open_lo: bool) {
        let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
        if !ok {
            let open = if open_lo { "(" } else { "[" };
            self.errors
                .push(format!("{name} = {v} is outside {open}{lo}, {hi}]"));
        }
    }

    /// An integer in `lo..=hi`.
    pub(crate) fn count(&mut self, name: &str, v: usize, lo: usize, hi: usize) {
        if v < lo || v > hi {
            self.errors
                .push(format!("{name} = {v} is outside [{lo}, {hi}]"));
        }
    }

    /// A free-form condition between fields.
    pub(crate) fn require(&mut self, ok: bool, message: String) {
        if !ok {
            self.errors.push(message);
        }
    }

    pub(crate) fn finish(self) -> Result<()> {
        if self.errors.is_empty() {
            Ok(())
        } else {
            Err(Error::Config(self.errors.join("; ")))
        }
    }
}

impl BodySpec {
    fn check(&self, c: &mut Check, name: &str) {
        c.range(&format!("{name}.radius"), self.radius, 0.0, 0.5, true);
        c.range(
            &format!("{name}.max_speed"),
            self.max_speed,
            0.0,
            10.0,
            true,
        );
        c.range(&format!("{name}.accel"), self.accel, 0.0, 100.0, true);
        c.range(
            &format!("{name}.turn_rate"),
            self.turn_rate,
            0.0,
            100.0,
            true,
        );
        c.range(
            &format!("{name}.min_speed"),
            self.min_speed,
            -self.max_speed,
            0.0,
            false,
        );
    }
}

impl Config {
    /// Every section's checks, in the config's order (the message lists them in it).
    pub(crate) fn check_into(&self, c: &mut Check) {
        self.check_world(c);
        self.check_task(c);
        self.check_reward(c);
        self.check_emotion(c);
        self.check_train(c);
    }

    /// The world: step, arena, bodies, counts and MPE's constants.
    fn check_world(&self, c: &mut Check) {
        let w = &self.world;
        c.range("world.dt", w.dt, 0.0, 1.0, true);
        c.range("world.arena_half", w.arena_half, 0.0, 10.0, true);
        w.chaser.check(c, "world.chaser");
        w.target.check(c, "world.target");
        c.range("world.obstacle_radius", w.obstacle_radius, 0.0, 0.5, true);
        c.count("world.chasers", w.chasers, 2, super::MAX_CHASERS);
        c.count("world.obstacles", w.obstacles, 0, super::MAX_OBSTACLES);
        c.require(
            self.task.start == Start::Random || (w.chasers == 3 && w.obstacles == 2),
            format!(
                "task.start = {} places Table 3's 3 chasers and 2 obstacles; world.chasers = {} and world.obstacles = {} need task.start = random",
                self.task.start.name(),
                w.chasers,
                w.obstacles
            ),
        );
        c.range("world.mpe.damping", w.mpe.damping, 0.0, 0.99, false);
        c.range(
            "world.mpe.contact_force",
            w.mpe.contact_force,
            0.0,
            1e4,
            false,
        );
        c.range(
            "world.mpe.contact_margin",
            w.mpe.contact_margin,
            0.0,
            1.0,
            true,
        );
        c.range("world.mpe.mass", w.mpe.mass, 0.0, 100.0, true);
    }

    /// The task: episode length, sensing, start boxes and the target's parameters.
    fn check_task(&self, c: &mut Check) {
        let w = &self.world;
        let t = &self.task;
        c.count("task.episode_len", t.episode_len, 1, 10_000);
        c.range("task.sense_range", t.sense_range, 0.0, 100.0, true);
        c.range(
            "task.random_mover_box",
            t.random_mover_box,
            0.0,
            w.arena_half,
            true,
        );
        c.range(
            "task.random_obstacle_box",
            t.random_obstacle_box,
            0.0,
            w.arena_half,
            false,
        );
        c.range(
            "task.evade.panic_range",
            t.evade.panic_range,
            0.0,
            10.0,
            false,
        );
        c.range(
            "task.evade.repel_range",
            t.evade.repel_range,
            0.0,
            2.0,
            false,
        );
        c.range("task.evade.noise", t.evade.noise, 0.0, 2.0, false);
        c.range("task.evade.cruise", t.evade.cruise, 0.0, 1.0, false);
        c.range("task.evade.lookahead", t.evade.lookahead, 0.0, 2.0, false);
        c.range("task.evade.clearance", t.evade.clearance, 0.0, 1.0, false);
        c.count("task.evade.hemmed_by", t.evade.hemmed_by, 0, 16);
        c.range("task.evade.reach", t.evade.reach, 0.0, 2.0, false);
        c.range("task.evade.turn_brake", t.evade.turn_brake, 0.0, 1.0, false);
        c.range("task.walk_turn_noise", t.walk_turn_noise, 0.0, 10.0, false);
    }

    /// Section 3.1's rewards and eq. 5's distance term.
    fn check_reward(&self, c: &mut Check) {
        let w = &self.world;
        let r = &self.reward;
        c.range("reward.search_bonus", r.search_bonus, 0.0, 1000.0, false);
        c.range(
            "reward.obstacle_penalty",
            r.obstacle_penalty,
            -1000.0,
            0.0,
            false,
        );
        c.range("reward.lambda", r.lambda, 0.0, 10.0, false);
        c.range("reward.crowd_min_dist", r.crowd_min_dist, 0.0, 1.0, true);
        c.range("reward.bound_start", r.bound_start, 0.0, w.arena_half, true);
        c.range("reward.bound_scale", r.bound_scale, 0.0, 1000.0, false);
        c.range("reward.distance_coef", r.distance_coef, 0.0, 10.0, false);
        c.range("reward.env_gain", r.env_gain, 0.0, 10.0, false);
    }

    /// Eqs. 10-14's weights and rho's clamp.
    fn check_emotion(&self, c: &mut Check) {
        let e = &self.emotion;
        c.range("emotion.phi", e.phi, 0.0, 1.0, false);
        c.range("emotion.delta", e.delta, 0.0, 1.0, false);
        c.range("emotion.omega", e.omega, 0.0, 1.0, false);
        c.range("emotion.k", e.k, 0.0, 1.0, false);
        c.range("emotion.rho_min", e.rho_min, -100.0, 100.0, false);
        c.range("emotion.rho_max", e.rho_max, -100.0, 100.0, false);
        c.require(
            !(e.rho_min.is_finite() && e.rho_max.is_finite()) || e.rho_min < e.rho_max,
            format!(
                "emotion.rho_min = {} must be below emotion.rho_max = {}",
                e.rho_min, e.rho_max
            ),
        );
        c.range("emotion.zero_eps", e.zero_eps, 0.0, 1.0, true);
    }

    /// The learners, the opt-in teacher, and what they need of the task.
    fn check_train(&self, c: &mut Check) {
        let t = &self.train;
        c.count("train.episodes", t.episodes, 1, 10_000_000);
        c.range("train.gamma", t.gamma, 0.0, 1.0, false);
        c.range("train.actor_lr", t.actor_lr, 0.0, 1.0, true);
        c.range("train.critic_lr", t.critic_lr, 0.0, 1.0, true);
        c.count("train.batch_size", t.batch_size, 1, 65_536);
        c.count("train.replay_capacity", t.replay_capacity, 1, 10_000_000);
        c.require(
            t.replay_capacity >= t.batch_size,
            format!(
                "train.replay_capacity = {} must be at least train.batch_size = {}",
                t.replay_capacity, t.batch_size
            ),
        );
        c.count("train.update_every", t.update_every, 1, 1_000_000);
        c.count("train.learning_starts", t.learning_starts, 1, 100_000_000);
        c.range("train.tau", t.tau, 0.0, 1.0, false);
        c.range("train.grad_clip", t.grad_clip, 0.0, 1e6, true);
        c.range("train.actor_reg", t.actor_reg, 0.0, 10.0, false);
        c.count("train.hidden", t.hidden, 1, 4096);
        c.range("train.noise_start", t.noise_start, 0.0, 10.0, false);
        c.range("train.noise_end", t.noise_end, 0.0, 10.0, false);
        c.range("train.noise_decay", t.noise_decay, 0.0, 1.0, false);
        c.range("train.noise_corr", t.noise_corr, 0.0, 0.999, false);
        c.count("train.checkpoint_every", t.checkpoint_every, 1, 10_000_000);
        c.range(
            "train.checkpoint_seconds",
            t.checkpoint_seconds,
            0.0,
            1e9,
            false,
        );
        c.count("train.demo_episodes", t.demo_episodes, 0, t.episodes);
        c.range("train.demo_bc", t.demo_bc, 0.0, 1e3, false);
        if t.demo_bc > 0.0 {
            c.count("train.demo_batch", t.demo_batch, 1, t.batch_size);
            let demo_steps = t.demo_episodes.saturating_mul(self.task.episode_len);
            c.require(
                t.demo_episodes > 0 && t.engine == Engine::Fast,
                format!(
                    "train.demo_bc = {} imitates demonstrations: it needs train.demo_episodes > 0 \
                     (it is {}) and train.engine = fast",
                    t.demo_bc, t.demo_episodes
                ),
            );
            c.require(
                demo_steps < t.replay_capacity,
                format!(
                    "train.demo_bc keeps the demonstrations in the replay: train.demo_episodes = {} \
                     of up to task.episode_len = {} steps must fit below train.replay_capacity = {}",
                    t.demo_episodes, self.task.episode_len, t.replay_capacity
                ),
            );
        }
        c.range("train.dagger", t.dagger, 0.0, 1e3, false);
        c.require(
            t.dagger == 0.0 || t.engine == Engine::Fast,
            format!(
                "train.dagger = {} imitates the script's labels: it needs train.engine = fast",
                t.dagger
            ),
        );
        c.require(
            self.task.chaser_action == ChaserAction::Accel
                || self.world.dynamics == Dynamics::Paper,
            "task.chaser_action = speed sets eq. 4's speed, which world.dynamics = mpe does not \
             have; set it to accel, or world.dynamics = paper"
                .to_string(),
        );
        c.range("train.icm.eta", t.icm.eta, 0.0, 1e3, false);
        c.range("train.icm.beta", t.icm.beta, 0.0, 1.0, false);
        c.range("train.icm.lr", t.icm.lr, 0.0, 1.0, true);
        c.count("train.icm.feature", t.icm.feature, 1, 4096);
        c.count("train.icm.hidden", t.icm.hidden, 1, 4096);
    }
}
