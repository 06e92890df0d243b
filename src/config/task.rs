//! The target-search task on the world (SPEC 1.2-1.5 and section 3.1): starts, the target's
//! behaviour, what a chaser observes and how it acts, the success test, and the rewards.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Where an episode starts (SPEC 1.2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Start {
    /// The paper's Table 3, "Initial Positions 1".
    #[default]
    Fixed1,
    /// The paper's Table 3, "Initial Positions 2".
    Fixed2,
    /// Uniform, rejection-sampled so that nothing overlaps.
    Random,
}

/// How the target moves (SPEC 1.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetBehaviour {
    /// Flees the chasers, avoiding walls and obstacles.
    #[default]
    Evade,
    /// A smooth random walk.
    Random,
    /// Stays where it starts.
    Static,
    /// Its action is given by the caller.
    External,
    /// A DDPG prey trained beside the chasers on MPE's good-agent reward ([`crate::learn::prey`]).
    Learned,
}

/// When a chaser has "searched" the target (SPEC 1.5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Criterion {
    /// Eq. 15: the target lies inside the chaser's disc, and the chaser overlaps nothing else.
    #[default]
    Contain,
    /// MPE's collision test: the two discs overlap.
    Touch,
}

/// The evading target's steering (SPEC 1.3; the numbers are ours, the paper gives none).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EvadeConfig {
    /// A chaser closer than this makes the target run at full speed; SPEC's "~0.8".
    pub panic_range: f64,
    /// Walls and obstacles closer than this repel the target; SPEC's "~0.3".
    pub repel_range: f64,
    /// Standard deviation of the noise added to the unit steering direction; "a little".
    pub noise: f64,
    /// Speed when no chaser is near, as a fraction of max speed.
    pub cruise: f64,
    /// How far ahead the target checks that its way is clear of walls and obstacles (0: off).
    pub lookahead: f64,
    /// A heading is a way out only if its look-ahead segment stays this far from every chaser;
    /// with none, the target is hemmed in and stands (but see `hemmed_by`; 0: off, it always
    /// runs).
    pub clearance: f64,
    /// How many chasers within `clearance` it takes to hem the target in: a target that has
    /// no way out (none clears `clearance`) stands only with this many that near, and otherwise
    /// runs at full speed along the heading with the most room. 0, the calibration's, and 1:
    /// any (a lone chaser and a wall then corner it: docs/TUNING.md, "A target that one chaser
    /// cannot corner").
    pub hemmed_by: usize,
    /// How much of its reach a chaser is credited with when a heading's room is measured: the
    /// least distance from the chaser at the closest approach and at a third, two thirds and
    /// all of the look-ahead, each less `reach` times the way the chaser can go at top speed
    /// while the target gets there at its own (0, the calibration's: the look-ahead point's
    /// distance from the chasers' present positions).
    pub reach: f64,
    /// Slowing down to turn back: for a wanted heading more than 90 degrees off its own (error
    /// e), the speed is times 1 + turn_brake cos e (0: off; 1: it stops to turn right round).
    pub turn_brake: f64,
}

impl Default for EvadeConfig {
    fn default() -> Self {
        EvadeConfig {
            panic_range: 0.8,
            repel_range: 0.3,
            noise: 0.2,
            cruise: 0.5,
            lookahead: 0.5,
            clearance: 0.4,
            hemmed_by: 0,
            reach: 0.0,
            turn_brake: 0.75,
        }
    }
}

/// The target-search task on the world (SPEC 1.2-1.5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskConfig {
    /// Steps per episode, T; the paper's Table 2: 50.
    pub episode_len: usize,
    /// Initial positions; the paper's experiment 1 (`fixed1`, `fixed2`) or 2 (`random`).
    pub start: Start,
    /// What the target does; SPEC 1.3 defaults to `evade`.
    pub target: TargetBehaviour,
    /// Search success test; eq. 15 (`contain`) is the paper's.
    pub criterion: Criterion,
    /// Take the criterion's distance test at the chaser's closest approach to the target during
    /// the step (both go straight within a step of eq. 4, and of MPE's `p += v dt`), not only at
    /// the step's end; the overlap clauses stay the step end's. SPEC 1.5 ("at step t"): false.
    /// At top speed a chaser moves 0.1 per step, four times eq. 15's window of 0.025 around the
    /// target's centre (MPE's radii), so a chaser that runs through the target at speed is
    /// usually seen before or after it, never inside.
    pub swept: bool,
    /// A chaser sees the target within this distance; SPEC 1.4: the whole arena (> 2 sqrt 2).
    pub sense_range: f64,
    /// Random starts: movers uniform in [-b, b]^2; SPEC 1.2: 0.9.
    pub random_mover_box: f64,
    /// Random starts: obstacles uniform in [-b, b]^2; SPEC 1.2: 0.7.
    pub random_obstacle_box: f64,
    /// The `evade` behaviour's parameters.
    pub evade: EvadeConfig,
    /// The `random` behaviour: standard deviation of the heading change per step, radians.
    pub walk_turn_noise: f64,
    /// The frame of the observation's relative vectors; SPEC 1.4: `world`.
    pub obs_frame: ObsFrame,
    /// How the observation gives the target's position; SPEC 1.4: `offset`.
    pub obs_target: ObsTarget,
    /// One more float at the end of each chaser's observation, `catcher`: 1 on the chaser
    /// nearest the target (the first of equals) while the target is seen, else 0. SPEC 1.4:
    /// false. It adds no information (the offsets hold it) but the feature that decides who
    /// lands under every scripted team, which a small ReLU net does not compute from the offsets
    /// (tuning log "DAgger": a clone of `nearest` contains 43 % of random starts without it, 67 %
    /// with it).
    pub obs_catcher: bool,
    /// What a chaser's second action means in `paper` dynamics; eq. 4: `accel`.
    pub chaser_action: ChaserAction,
}

impl Start {
    /// The name used in configs, the CLI and the metrics (the paper's experiment).
    pub fn name(self) -> &'static str {
        match self {
            Start::Fixed1 => "fixed1",
            Start::Fixed2 => "fixed2",
            Start::Random => "random",
        }
    }

    /// Parses a name as [`Start::name`] writes it.
    pub fn parse(name: &str) -> Result<Start> {
        match name {
            "fixed1" => Ok(Start::Fixed1),
            "fixed2" => Ok(Start::Fixed2),
            "random" => Ok(Start::Random),
            other => Err(Error::Config(format!(
                "experiment = {other} is not one of fixed1, fixed2, random"
            ))),
        }
    }
}

/// How a chaser observes where the target is (the `target_pos` and `target_seen` fields).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObsTarget {
    /// SPEC 1.4: the offset `p_t - p_i`, and 1 for seen.
    #[default]
    Offset,
    /// The offset's unit vector, and its length in place of the 1 for seen (a deviation).
    Bearing,
}

/// What a chaser's second action a1 sets (`paper` dynamics; the first, a0, always turns).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ChaserAction {
    /// Eq. 4: a1 is the acceleration, `v += a1 * accel * dt`.
    #[default]
    Accel,
    /// a1 asks for the speed `(a1 + 1) / 2 * max_speed`, reached through eq. 4's acceleration
    /// at most (a deviation: a servo between the policy and eq. 4, as the scripted teams steer).
    Speed,
}

/// The frame in which a chaser observes the others (obstacles, teammates, the target).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObsFrame {
    /// The arena's axes (SPEC 1.4).
    #[default]
    World,
    /// Rotated by minus the chaser's heading: x ahead, y to the left.
    Body,
}

impl Default for TaskConfig {
    fn default() -> Self {
        TaskConfig {
            episode_len: 50,
            start: Start::Fixed1,
            target: TargetBehaviour::Evade,
            criterion: Criterion::Contain,
            swept: false,
            sense_range: 3.0,
            random_mover_box: 0.9,
            random_obstacle_box: 0.7,
            evade: EvadeConfig::default(),
            walk_turn_noise: 0.5,
            obs_frame: ObsFrame::World,
            obs_target: ObsTarget::Offset,
            obs_catcher: false,
            chaser_action: ChaserAction::Accel,
        }
    }
}

/// Whose reward a critic learns from (SPEC 2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RewardMode {
    /// Cooperative: every critic learns from the team reward R(t), eq. 5.
    #[default]
    Team,
    /// Critic i learns from its own R_i(t).
    Individual,
}

/// The environmental rewards of section 3.1 and the distance term of eq. 5.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardConfig {
    /// r1: a chaser that searched the target this step; section 3.1: +10.
    pub search_bonus: f64,
    /// r2: a chaser that collides with an obstacle; section 3.1: -2.
    pub obstacle_penalty: f64,
    /// r3's collision penalty factor lambda; SPEC 2: 0.1 (the paper gives no value).
    pub lambda: f64,
    /// r3 divides by max(distance, this), so that overlapping centres stay finite; SPEC 2: 0.01.
    pub crowd_min_dist: f64,
    /// r4 starts where max(|x|, |y|) reaches this; section 3.1: 0.9.
    pub bound_start: f64,
    /// r4's slope; section 3.1: 10.
    pub bound_scale: f64,
    /// Eq. 5's distance coefficient: R_i includes -c * d_i; c = 0.1.
    pub distance_coef: f64,
    /// Team or individual reward for the critics; SPEC 2: team.
    pub mode: RewardMode,
    /// What the critics learn from counts r_e (r1-r4) this many times: -c d + g r_e, plus any
    /// intrinsic part. Eq. 5: 1. With 2 it is what MADDPG-E learns from when C = 1 (eq. 13's
    /// r_em = C r_e), the control arm of the map (`compare --algos maddpg-2re`). The episode's
    /// reported return and score do not change.
    pub env_gain: f64,
}

impl Default for RewardConfig {
    fn default() -> Self {
        RewardConfig {
            search_bonus: 10.0,
            obstacle_penalty: -2.0,
            lambda: 0.1,
            crowd_min_dist: 0.01,
            bound_start: 0.9,
            bound_scale: 10.0,
            distance_coef: 0.1,
            mode: RewardMode::Team,
            env_gain: 1.0,
        }
    }
}
