//! Greedy evaluation: episodes on a copy of the task with a given way to act (the learners'
//! actors, or a scripted team), no noise, starts and the target's noise from `Rng::new(seed)`.
//!
//! Besides success and search time it counts how the catches were made: in how many successful
//! episodes at least two chasers stood within [`TEAM_RADIUS`] of the target at the catch (a
//! team's catch rather than one chaser's rush).
//!
//! ```
//! use maddpg_e::config::Config;
//! use maddpg_e::evaluate::evaluate;
//! // A team that stands still never finds an evading target.
//! let ev = evaluate(&Config::default(), 3, 1, false, |_, _| Ok(vec![[0.0, -1.0]; 3])).unwrap();
//! assert_eq!((ev.episodes, ev.successes), (3, 0));
//! assert_eq!(ev.mean_search_time, 5.0);
//! ```

use crate::config::{Config, TargetBehaviour};
use crate::env::frame::push_frame;
use crate::env::obs::{obs_dim, observe};
use crate::env::scenario::{RewardParts, Scenario};
use crate::error::{Error, Result};
use crate::rng::Rng;

/// The distance to the target within which a chaser counts as taking part in a catch.
pub const TEAM_RADIUS: f64 = 0.3;

/// A greedy evaluation's results.
#[derive(Clone, Debug, Default)]
pub struct Evaluation {
    pub episodes: usize,
    pub successes: usize,
    /// Mean over episodes of steps-to-success times dt (T dt when not found).
    pub mean_search_time: f64,
    /// Successful episodes with at least two chasers within [`TEAM_RADIUS`] of the target at
    /// the catch.
    pub team_catches: usize,
    /// Mean over episodes of the episode's summed team reward, extrinsic (eq. 5 without the
    /// emotion term, averaged over chasers), what a standing team is to be compared with.
    pub mean_return: f64,
    /// [`Evaluation::mean_return`] term by term (eq. 5's distance term, r1, r2, r3, r4): which
    /// penalty a team pays for how it catches.
    pub mean_parts: RewardParts,
    /// Flat frames (see `frame.rs`) of the first episode, start included, if asked for.
    pub frames: Vec<f32>,
}

impl Evaluation {
    /// The share of episodes in which the target was found.
    pub fn success_rate(&self) -> f64 {
        self.successes as f64 / self.episodes.max(1) as f64
    }
}

/// Runs `episodes` episodes of `cfg`'s task, each step's chaser actions from
/// `act(scenario, observations)`; records the first episode's frames if `with_frames`.
/// A learned target (`task.target = learned`) needs its actor: see [`evaluate_against`].
pub fn evaluate(
    cfg: &Config,
    episodes: usize,
    seed: u64,
    with_frames: bool,
    act: impl FnMut(&Scenario, &[f32]) -> Result<Vec<[f64; 2]>>,
) -> Result<Evaluation> {
    if cfg.task.target == TargetBehaviour::Learned {
        return Err(Error::Input(
            "task.target = learned: the target's moves come from its trained actor, so evaluate a \
             model trained with it (maddpg-e eval --model DIR/model.safetensors)"
                .into(),
        ));
    }
    evaluate_against(cfg, episodes, seed, with_frames, act, |_| Ok(None))
}

/// [`evaluate`] with the target's action of each step from `target(scenario)` (used by the
/// `external` and `learned` behaviours; `None`: the behaviour's own).
pub fn evaluate_against(
    cfg: &Config,
    episodes: usize,
    seed: u64,
    with_frames: bool,
    mut act: impl FnMut(&Scenario, &[f32]) -> Result<Vec<[f64; 2]>>,
    mut target: impl FnMut(&Scenario) -> Result<Option<[f64; 2]>>,
) -> Result<Evaluation> {
    let mut rng = Rng::new(seed);
    let mut sc = Scenario::new(cfg);
    let team = cfg.team();
    let mut obs = vec![0.0; team.chasers * obs_dim(team)];
    let mut ev = Evaluation {
        episodes,
        ..Evaluation::default()
    };
    let (mut time_sum, mut return_sum) = (0.0, 0.0);
    // Every chaser's every step, term by term; a mean per chaser and episode at the end.
    let mut parts = RewardParts::default();
    for k in 0..episodes {
        sc.reset(&mut rng);
        let record = with_frames && k == 0;
        if record {
            push_frame(&sc, k + 1, None, &mut ev.frames);
        }
        loop {
            observe(&sc, &mut obs);
            let actions = act(&sc, &obs)?;
            let t = target(&sc)?;
            let out = sc.step(&actions, t, &mut rng);
            let rewards = &out.rewards[..team.chasers];
            return_sum += rewards.iter().map(|r| r.extrinsic()).sum::<f64>() / team.chasers as f64;
            for r in rewards {
                parts += *r;
            }
            if record {
                push_frame(&sc, k + 1, Some(&out), &mut ev.frames);
            }
            if out.terminated {
                let t = sc.world.target().pos;
                let near = sc
                    .world
                    .chasers()
                    .iter()
                    .filter(|m| m.pos.distance(t) <= TEAM_RADIUS)
                    .count();
                ev.team_catches += (near >= 2) as usize;
            }
            if out.terminated || out.truncated {
                break;
            }
        }
        let found = sc.tally.success_step;
        ev.successes += found.is_some() as usize;
        time_sum += found.unwrap_or(cfg.task.episode_len) as f64 * cfg.world.dt;
    }
    let per_episode = |x: f64| {
        if episodes > 0 {
            x / episodes as f64
        } else {
            0.0
        }
    };
    ev.mean_search_time = per_episode(time_sum);
    ev.mean_return = per_episode(return_sum);
    ev.mean_parts = parts.scaled(per_episode(1.0) / team.chasers as f64);
    Ok(ev)
}
