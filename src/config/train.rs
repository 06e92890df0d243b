//! The learners' hyperparameters (SPEC 4; the paper's Table 2 where it has them), the curiosity
//! module's, and the opt-in scripted teacher's.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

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
    /// committed comparison, `results/before29-ablation-phi0`, was planned under it.)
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
    /// The CLI writes a resumable snapshot at every this many episodes (and on Ctrl-C or
    /// SIGTERM), once `checkpoint_seconds` have passed since the last. 1,000 episodes: 1-10 s of
    /// a `paper` run on the Zen 5 host. It changes nothing in the results.
    pub checkpoint_every: usize,
    /// The least time between two snapshots, in seconds of the CLI's session: at 60 (the
    /// default) an interruption loses at most about a minute, and a 30,000-episode `paper` run
    /// writes 1-2 snapshots instead of 29 (each up to 473 MB, nearly all of it the replay buffer:
    /// 15-17 s of a 136 s run, docs/BENCHMARKS.md). 0 snapshots at every `checkpoint_every`
    /// episodes. It changes nothing in the results.
    pub checkpoint_seconds: f64,
    /// How an update round is computed: `fast` (hand-written passes, `src/fastmlp.rs`) or
    /// `candle` (candle's ops and autograd). They agree to float rounding, not bit for bit.
    pub engine: Engine,
    /// Learning from demonstrations (Vecerik et al. 2017, Nair et al. 2018): the first this many
    /// episodes are driven by the scripted `encircle` team (`src/scripted.rs`) plus the same
    /// exploration noise, and stored like any other; the actors act from the next one on. 0
    /// (the default) is the paper's: no demonstrations. A scripted teacher: not in the paper.
    pub demo_episodes: usize,
    /// Which scripted team drives the demonstrations and labels `dagger`'s steps: `encircle` (the
    /// default, the paper's encircling strategy), `nearest` (the nearest chaser lands on the
    /// target, the others stand clear; the tuning log "Who lands": it contains as often, and is a
    /// smoother map to clone), `gather` (`nearest` until the catcher is within 0.3, then the
    /// others come in to 0.27: a team catch) or `wait` (`gather`, but the catcher stands off at
    /// 0.3 until a holder is within 0.28: the team's catch on every start; the tuning log "A
    /// catcher that waits").
    pub demo_policy: DemoPolicy,
    /// The weight of a behaviour-cloning term on the demonstrations, Q-filtered (DDPGfD's
    /// successor, Nair et al. 2018): the demonstrations are kept in the replay for the whole
    /// run, `demo_batch` of them join every update's batch (critics and actors learn from them
    /// like any row), and on those rows chaser i's actor loss adds
    /// `demo_bc * |mu_i(o_i) - a_i|^2` (the mean over the rows) wherever the critic values the
    /// demonstrated action above the actor's, `Q_i(o, a) > Q_i(o, a_-i, mu_i(o_i))`. 0 (the
    /// default) is the paper's: no imitation. Needs `demo_episodes` and `engine = fast`.
    pub demo_bc: f64,
    /// Nair et al.'s Q-filter on `demo_bc`: imitate a demonstrated action only where the critic
    /// values it above the actor's (true, the default). False imitates every demonstration row, as
    /// DDPGfD's supervised term does (a diagnostic, the tuning log "Who lands").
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
            checkpoint_seconds: 60.0,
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
