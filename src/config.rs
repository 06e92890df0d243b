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

use crate::error::{from_json_with_path, Error, Result};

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

/// Which learner (SPEC 4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Algorithm {
    /// MADDPG (Lowe et al. 2017) on the extrinsic reward.
    #[serde(rename = "maddpg")]
    Maddpg,
    /// MADDPG plus Pathak's intrinsic curiosity module per chaser.
    #[serde(rename = "maddpg-icm")]
    MaddpgIcm,
    /// MADDPG plus the emotion reward of eq. 13: the paper's algorithm.
    #[default]
    #[serde(rename = "maddpg-e")]
    MaddpgE,
}

impl Algorithm {
    /// The name used in configs, the CLI and the metrics.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Maddpg => "maddpg",
            Algorithm::MaddpgIcm => "maddpg-icm",
            Algorithm::MaddpgE => "maddpg-e",
        }
    }

    /// Parses a name as [`Algorithm::name`] writes it.
    pub fn parse(name: &str) -> Result<Algorithm> {
        match name {
            "maddpg" => Ok(Algorithm::Maddpg),
            "maddpg-icm" => Ok(Algorithm::MaddpgIcm),
            "maddpg-e" => Ok(Algorithm::MaddpgE),
            other => Err(Error::Config(format!(
                "algorithm = {other} is not one of maddpg, maddpg-icm, maddpg-e"
            ))),
        }
    }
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

/// Pathak et al.'s intrinsic curiosity module, one per chaser on its own observation (SPEC 4).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IcmConfig {
    /// Scale of the bonus `eta * 0.5 |f(phi(o), a) - phi(o')|^2`; ours, chosen so that the
    /// bonus starts near the size of the -0.1 d distance term (SPEC 4 leaves it to tuning).
    pub eta: f64,
    /// Weight of the forward loss: (1 - beta) L_inv + beta L_fwd; Pathak et al.: 0.2.
    pub beta: f64,
    /// Adam learning rate of the module; Pathak et al.: 1e-3.
    pub lr: f64,
    /// Size of the feature phi(o); SPEC 4: 32.
    pub feature: usize,
    /// Hidden width of the encoder, inverse and forward models; SPEC 4: 64.
    pub hidden: usize,
    /// With the fast engine, the module's per-step bonus and its update on the hand-written
    /// passes (default true; equal to candle's to float rounding: `maddpg-e bench`'s
    /// `icm_bonus_us` and `icm_update_ms` against their candle figures). The MADDPG-ICM runs
    /// committed before it existed used candle's: `--set train.icm.fast=false` reruns them as
    /// they ran. (`fast_bonus`, its name for a few commits, is read as this field: one
    /// committed comparison, `results/ablation-phi0`, was planned under it.)
    #[serde(alias = "fast_bonus")]
    pub fast: bool,
}

impl Default for IcmConfig {
    fn default() -> Self {
        IcmConfig {
            eta: 0.1,
            beta: 0.2,
            lr: 1e-3,
            feature: 32,
            hidden: 64,
            fast: true,
        }
    }
}

/// The learners' hyperparameters (SPEC 4; the paper's Table 2 where it has them).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainConfig {
    /// MADDPG, MADDPG-ICM or MADDPG-E.
    pub algorithm: Algorithm,
    /// Seed of the one RNG: weights, noise, replay sampling, random starts, the target's noise.
    pub seed: u64,
    /// Episodes to train; Table 2: 30,000.
    pub episodes: usize,
    /// Discount factor gamma; Table 2: 0.98.
    pub gamma: f64,
    /// Actor learning rate; Table 2: 0.01.
    pub actor_lr: f64,
    /// Critic learning rate; Table 2: 0.01.
    pub critic_lr: f64,
    /// Minibatch size; Table 2: 1024.
    pub batch_size: usize,
    /// Replay capacity in joint transitions; Table 2: 1e6.
    pub replay_capacity: usize,
    /// One update round every this many environment steps; openai/maddpg: 100.
    pub update_every: usize,
    /// Updates start once the buffer holds this many transitions; openai/maddpg: batch * T.
    pub learning_starts: usize,
    /// Soft target update rate tau, eq. 9; openai/maddpg: 0.01.
    pub tau: f64,
    /// Gradient norm clip per variable and agent; openai/maddpg: 0.5.
    pub grad_clip: f64,
    /// Weight of the actor's pre-tanh regulariser; openai/maddpg: 1e-3.
    pub actor_reg: f64,
    /// Hidden width of actors and critics; SPEC 4 and openai/maddpg: 64.
    pub hidden: usize,
    /// Exploration noise sigma at the start; SPEC 4: 0.3 (presets that change it: docs/DESIGN.md's
    /// table).
    pub noise_start: f64,
    /// Exploration noise sigma after the decay; SPEC 4: 0.05.
    pub noise_end: f64,
    /// Fraction of the episodes over which sigma decays linearly; SPEC 4: 0.6.
    pub noise_decay: f64,
    /// Exploration noise correlated in time: the chasers' noise follows the AR(1) process
    /// `n_t = rho n_{t-1} + sqrt(1 - rho^2) sigma eps_t` within an episode (a discrete
    /// Ornstein-Uhlenbeck process, DDPG's own exploration; Lillicrap et al. 2015), drawn afresh
    /// as `sigma eps` at each episode's first step, so that its spread stays sigma while a
    /// push (braking, a turn) lasts about `1 / (1 - rho)` steps. 0 (the default) is SPEC 4's
    /// independent Gaussian noise.
    pub noise_corr: f64,
    /// The CLI writes a resumable snapshot every this many episodes. 1,000: about 20-45 s of a
    /// `paper` run and 5-30 s of a `browser` run here, so an interruption loses under a minute.
    /// It changes nothing in the results.
    pub checkpoint_every: usize,
    /// How an update round is computed: `fast` (hand-written passes, `src/fastmlp.rs`) or
    /// `candle` (candle's ops and autograd). They agree to float rounding, not bit for bit.
    pub engine: Engine,
    /// Learning from demonstrations (Vecerik et al. 2017, Nair et al. 2018): the first this many
    /// episodes are driven by the scripted `encircle` team (`src/scripted.rs`) plus the same
    /// exploration noise, and stored like any other; the actors act from the next one on. 0
    /// (the default) is the paper's: no demonstrations. A scripted teacher: not in the paper.
    pub demo_episodes: usize,
    /// Which scripted team drives the demonstrations and labels `dagger`'s steps: `encircle`
    /// (the default, the paper's encircling strategy), `nearest` (the nearest chaser lands on
    /// the target, the others stand clear; the tuning log "Who lands": it contains as often, and is a
    /// smoother map to clone), `close` (the nearest lands, the others hold a ring around the
    /// target: `encircle` without the ring's forming; the tuning log "DAgger"), `gather` (`nearest`
    /// until the catcher is within 0.3, then the others come in to 0.27: a team catch),
    /// `flank` (`gather`, but a holder beyond the target from the catcher comes in at once) or
    /// `wait` (`gather`, but the catcher stands off at 0.3 until a holder is within 0.28: the
    /// team's catch on every start; the tuning log "A catcher that waits").
    pub demo_policy: DemoPolicy,
    /// The weight of a behaviour-cloning term on the demonstrations, Q-filtered (DDPGfD's
    /// successor, Nair et al. 2018): the demonstrations are kept in the replay for the whole
    /// run, `demo_batch` of them join every update's batch (critics and actors learn from them
    /// like any row), and on those rows chaser i's actor loss adds
    /// `demo_bc * |mu_i(o_i) - a_i|^2` (the mean over the rows) wherever the critic values the
    /// demonstrated action above the actor's, `Q_i(o, a) > Q_i(o, a_-i, mu_i(o_i))`. 0 (the
    /// default) is the paper's: no imitation. Needs `demo_episodes` and `engine = fast`.
    pub demo_bc: f64,
    /// Nair et al.'s Q-filter on `demo_bc`: imitate a demonstrated action only where the
    /// critic values it above the actor's (true, the default). False imitates every
    /// demonstration row, as DDPGfD's supervised term does (a diagnostic, the tuning log "Who lands").
    pub demo_q_filter: bool,
    /// Demonstration rows added to each update's batch when `demo_bc > 0`; Nair et al.: 128
    /// beside 1,024 (an eighth).
    pub demo_batch: usize,
    /// DAgger's relabelling (Ross, Gordon and Bagnell 2011) as a cloning term on the actors'
    /// own states: every stored transition also holds the `demo_policy` script's noiseless
    /// action for the state it starts from (the script sees the world; the label is its
    /// action there), and on every batch row chaser i's actor loss adds
    /// `dagger * |mu_i(o_i) - label_i|^2` (the mean over the rows), Q-filtered as `demo_bc` is
    /// when `demo_q_filter` holds: only where `Q_i(o, a_-i, label_i) > Q_i(o, a_-i, mu_i(o_i))`.
    /// Where `demo_bc` clones the script on the script's states, this clones it on the states
    /// the actors reach, the remedy for compounding errors (tuning log "Who lands"). Needs
    /// `engine = fast`; 0 (the default) is the paper's: no imitation.
    pub dagger: f64,
    /// The curiosity module of `maddpg-icm`.
    pub icm: IcmConfig,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            algorithm: Algorithm::MaddpgE,
            seed: 1,
            episodes: 30_000,
            gamma: 0.98,
            actor_lr: 0.01,
            critic_lr: 0.01,
            batch_size: 1024,
            replay_capacity: 1_000_000,
            update_every: 100,
            learning_starts: 1024 * 50,
            tau: 0.01,
            grad_clip: 0.5,
            actor_reg: 1e-3,
            hidden: 64,
            noise_start: 0.3,
            noise_end: 0.05,
            noise_decay: 0.6,
            noise_corr: 0.0,
            checkpoint_every: 1_000,
            engine: Engine::Fast,
            demo_episodes: 0,
            demo_policy: DemoPolicy::Encircle,
            demo_bc: 0.0,
            demo_q_filter: true,
            demo_batch: 32,
            dagger: 0.0,
            icm: IcmConfig::default(),
        }
    }
}

/// How the learners' update round is computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// Hand-written forward and backward passes on the `gemm` kernels.
    #[default]
    Fast,
    /// candle's tensor operations and autograd (every run before the fast engine).
    Candle,
}

/// The presets, by name: `paper` (Table 2), `browser` (small enough to learn in a tab, what the
/// page trains) and `touch` (the `browser` preset until the task issue, on the target from
/// before the calibration: what the tuning log's earlier measurements ran).
pub const PRESETS: [&str; 3] = ["paper", "browser", "touch"];

/// Which equations move the bodies (SPEC 1.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Dynamics {
    /// The paper's kinematics, eq. 4: heading, speed, solid obstacles and walls.
    #[default]
    Paper,
    /// MPE2's force model (simple_tag_v3), for parity with PettingZoo.
    Mpe,
}

/// A mover's size and limits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Disc radius.
    pub radius: f64,
    /// Top speed (units per second).
    pub max_speed: f64,
    /// Acceleration at full throttle (paper: dv/dt; mpe: force per unit mass).
    pub accel: f64,
    /// Turn rate at full steer, rad/s (paper dynamics only).
    pub turn_rate: f64,
    /// Lowest speed (paper dynamics only): SPEC 1.1 clamps eq. 4's speed to [0, max_speed];
    /// below 0 the mover may drive backwards, down to this.
    #[serde(default)]
    pub min_speed: f64,
}

/// MPE's physical constants (MPE2 `core.World`), used by the `mpe` dynamics only.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MpeConfig {
    /// Velocity damping per step; MPE2 `World.damping` = 0.25.
    pub damping: f64,
    /// Stiffness of the soft contact; MPE2 `World.contact_force` = 1e2.
    pub contact_force: f64,
    /// Softness of the contact; MPE2 `World.contact_margin` = 1e-3.
    pub contact_margin: f64,
    /// Mass of every mover; MPE2 `Entity.initial_mass` = 1.
    pub mass: f64,
}

impl Default for MpeConfig {
    fn default() -> Self {
        MpeConfig {
            damping: 0.25,
            contact_force: 1e2,
            contact_margin: 1e-3,
            mass: 1.0,
        }
    }
}

/// The physical world (SPEC 1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorldConfig {
    /// Which dynamics; SPEC 1.1 makes the paper's eq. 4 the default.
    pub dynamics: Dynamics,
    /// Time step in seconds; MPE's `World.dt` = 0.1.
    pub dt: f64,
    /// Half the side of the square arena [-h, h]^2; SPEC 1: h = 1.
    pub arena_half: f64,
    /// The chasers; MPE simple_tag's adversaries (0.075, 1.0, 3.0) and SPEC's 5 rad/s.
    pub chaser: BodySpec,
    /// The target; MPE simple_tag's good agent (0.05, 1.3, 4.0) and SPEC's 6 rad/s.
    pub target: BodySpec,
    /// Obstacle radius; MPE simple_tag's landmarks, 0.2.
    pub obstacle_radius: f64,
    /// Number of chasers, 2 to 8 ([`crate::world::MAX_CHASERS`]); the paper's 3 (Table 3).
    pub chasers: usize,
    /// Number of obstacles, 0 to 8 ([`crate::world::MAX_OBSTACLES`]); the paper's 2 (Table 3).
    /// Other counts than the paper's 3 and 2 need `task.start = "random"`: Table 3 places
    /// exactly those.
    pub obstacles: usize,
    /// Constants of the `mpe` dynamics.
    pub mpe: MpeConfig,
}

impl WorldConfig {
    /// How many of each body, without the observation's layout (`obs_catcher` is false): for
    /// what the bodies alone size (frames, the target's observation, the start's placing).
    /// Anything sized by a chaser's observation takes [`Config::team`].
    pub fn counts(&self) -> crate::world::Team {
        crate::world::Team {
            chasers: self.chasers,
            obstacles: self.obstacles,
            obs_catcher: false,
        }
    }
}

impl Default for WorldConfig {
    fn default() -> Self {
        WorldConfig {
            dynamics: Dynamics::Paper,
            dt: 0.1,
            arena_half: 1.0,
            chaser: BodySpec {
                radius: 0.075,
                max_speed: 1.0,
                accel: 3.0,
                turn_rate: 5.0,
                min_speed: 0.0,
            },
            target: BodySpec {
                radius: 0.05,
                max_speed: 1.3,
                accel: 4.0,
                turn_rate: 6.0,
                min_speed: 0.0,
            },
            obstacle_radius: 0.2,
            chasers: 3,
            obstacles: 2,
            mpe: MpeConfig::default(),
        }
    }
}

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
    /// A DDPG prey trained beside the chasers on MPE's good-agent reward ([`crate::prey`]).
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
    /// with none, the hemmed-in target stands still (0: off, it always runs).
    pub clearance: f64,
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

/// The scripted team of `train.demo_episodes` (`src/env/scripted.rs`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DemoPolicy {
    /// The encircling strategy: stations on a ring, then the nearest goes in.
    #[default]
    Encircle,
    /// Only the landing: the nearest goes in, the others stand clear.
    Nearest,
    /// `nearest` until the catcher is within 0.3, then the others come in to 0.27.
    Gather,
    /// `gather`, with the catcher standing off at 0.3 until a holder is within 0.28.
    Wait,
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
        }
    }
}

/// When the emotion coefficient of an episode is applied (SPEC 3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Timing {
    /// Hold episode m's transitions until it ends, then label them with C_m.
    #[default]
    Relabel,
    /// Label episode m's transitions with C_{m-1}, known when the episode starts.
    Causal,
}

/// The emotion module, eqs. 10-14 (SPEC 3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EmotionConfig {
    /// Eq. 11's weight of joy, phi in [0, 1]; SPEC 3: 1.0.
    pub phi: f64,
    /// Eq. 11's weight of fear, delta in [0, 1]; SPEC 3: 0.5.
    pub delta: f64,
    /// Eq. 11's weight of sadness, omega in [0, 1]; SPEC 3: 0.5.
    pub omega: f64,
    /// Eq. 14's emotional motivation reward parameter k in [0, 1]; SPEC 3: 0.5.
    pub k: f64,
    /// Lower clamp of rho = H_{m-1}/H_m (the paper leaves it unbounded); SPEC 3: -1.
    pub rho_min: f64,
    /// Upper clamp of rho; SPEC 3: 2.
    pub rho_max: f64,
    /// |H_m| below this counts as zero, and rho = 1; SPEC 3: 1e-6.
    pub zero_eps: f64,
    /// Relabel (default) or causal timing of C.
    pub timing: Timing,
}

impl Default for EmotionConfig {
    fn default() -> Self {
        EmotionConfig {
            phi: 1.0,
            delta: 0.5,
            omega: 0.5,
            k: 0.5,
            rho_min: -1.0,
            rho_max: 2.0,
            zero_eps: 1e-6,
            timing: Timing::Relabel,
        }
    }
}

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
pub struct ConfigPatch(serde_json::Value);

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
fn merge(base: &mut serde_json::Value, patch: serde_json::Value) {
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
    /// The world's counts and the observation's layout (`task.obs_catcher`): what every array
    /// sized by the observation is made for.
    pub fn team(&self) -> crate::world::Team {
        crate::world::Team {
            obs_catcher: self.task.obs_catcher,
            ..self.world.counts()
        }
    }

    /// Reads a config from JSON over the defaults (the `paper` preset), then validates it.
    pub fn from_json(text: &str) -> Result<Config> {
        Config::default().merge_json(text)
    }

    /// A preset by name (see [`PRESETS`]).
    ///
    /// `browser` is the configuration the task issue kept (the tuning log (docs/TUNING.md), "The catcher flag",
    /// "Half the noise after the demonstrations" and "A catcher that waits": each chosen on seeds
    /// 1-10, reported once on seeds 11-20). It differs from `paper` (Table 2, SPEC's observations)
    /// where a browser tab needs it ([`tab_sized`], and an actor lr of 1e-3 against Table 2's
    /// 1e-2), and where the calibrated task's learners needed it, each a deviation in docs/DESIGN.md's
    /// design notes: eq. 15 (`contain`) from the first episode, the chaser's own frame, the
    /// target's bearing, a speed action, correlated exploration noise (rho 0.7) from sigma 0.15
    /// rather than 0.3, 500 episodes of the `wait` script (the catcher stands off until a holder is
    /// in) as demonstrations with a cloning term (weight 10, 128 rows), that script's labels on
    /// every step the actors take (DAgger, weight 100, imitated everywhere) and the catcher flag in
    /// the observation. The task itself, the evading target and eq. 15's window, is `paper`'s.
    /// `touch` is the `browser` preset as it was before: DDPG's learning rates, MPE's collision
    /// test and the target from before the calibration.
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
                // the tuning log "Half the noise after the demonstrations": sigma from 0.15, so that
                // the page's rolling success holds past the handover to the actors.
                t.noise_start = 0.15;
                // the tuning log "Demonstrations imitated", "DAgger with the nearest script's labels" and
                // "A catcher that waits": the `wait` script's, so that the catch is the team's.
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

    pub(crate) fn check_into(&self, c: &mut Check) {
        let w = &self.world;
        c.range("world.dt", w.dt, 0.0, 1.0, true);
        c.range("world.arena_half", w.arena_half, 0.0, 10.0, true);
        w.chaser.check(c, "world.chaser");
        w.target.check(c, "world.target");
        c.range("world.obstacle_radius", w.obstacle_radius, 0.0, 0.5, true);
        c.count("world.chasers", w.chasers, 2, crate::world::MAX_CHASERS);
        c.count(
            "world.obstacles",
            w.obstacles,
            0,
            crate::world::MAX_OBSTACLES,
        );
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
        c.range("task.evade.turn_brake", t.evade.turn_brake, 0.0, 1.0, false);
        c.range("task.walk_turn_noise", t.walk_turn_noise, 0.0, 10.0, false);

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
