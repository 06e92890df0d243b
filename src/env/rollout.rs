//! A scripted episode: set a state, play given actions for every mover, report each step.
//!
//! This is what `maddpg-e rollout` runs and what the MPE2 parity test compares against
//! PettingZoo/MPE2 itself. It never stops early: one output step per input action, also after
//! a search success.
//!
//! ```
//! use maddpg_e::rollout::{run_json, RolloutInput};
//! let input = r#"{"dynamics": "mpe", "chasers": [[-0.5, 0], [0, 0.5], [0.5, 0]],
//!   "target": [0, 0], "obstacles": [[0.8, 0.8], [-0.8, -0.8]],
//!   "actions": [[[1, 0], [0, 0], [0, 0], [0, 0]]]}"#;
//! let out = run_json(input).unwrap();
//! // mpe: p += v dt first (v = 0), then v = 0.75 v + accel * a * dt = 0.3.
//! assert!((out.steps[0].chaser_velocities[0][0] - 0.3).abs() < 1e-6);
//! ```

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::config::{Config, Criterion, Dynamics, TargetBehaviour};
use crate::env::scenario::Scenario;
use crate::error::{from_json_with_path, Error, Result};
use crate::rng::Rng;
/// A script plays the paper's world: 3 chasers, the target, 2 obstacles (the golden tests
/// against MPE2 use it).
const N_CHASERS: usize = 3;
const N_MOVERS: usize = N_CHASERS + 1;
const TARGET: usize = N_CHASERS;

/// The script: a start state and, per step, the three chasers' actions and then the target's.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RolloutInput {
    pub dynamics: Dynamics,
    pub chasers: [[f64; 2]; N_CHASERS],
    pub target: [f64; 2],
    pub obstacles: [[f64; 2]; 2],
    #[serde(default)]
    pub chaser_velocities: [[f64; 2]; N_CHASERS],
    #[serde(default)]
    pub target_velocity: [f64; 2],
    pub actions: Vec<[[f64; 2]; N_MOVERS]>,
    /// Which search test fills `searched`; eq. 15's `contain` unless given.
    #[serde(default)]
    pub criterion: Criterion,
}

/// The state and rewards after one step.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RolloutStep {
    pub chasers: [[f64; 2]; N_CHASERS],
    pub chaser_velocities: [[f64; 2]; N_CHASERS],
    pub target: [f64; 2],
    pub target_velocity: [f64; 2],
    /// Per chaser, the extrinsic reward `-0.1 d_i + r1 + r2 + r3 + r4`.
    pub rewards: [f64; N_CHASERS],
    pub searched: [bool; N_CHASERS],
    pub terminated: bool,
}

/// Every step of the script.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RolloutOutput {
    pub steps: Vec<RolloutStep>,
}

fn finite(name: &str, v: &[f64]) -> Result<()> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(k) => Err(Error::Input(format!(
            "{name}[{k}] = {} is not a finite number",
            v[k]
        ))),
        None => Ok(()),
    }
}

impl RolloutInput {
    /// Refuses non-finite numbers and actions outside [-1, 1], naming the entry.
    pub fn validate(&self) -> Result<()> {
        for (i, p) in self.chasers.iter().enumerate() {
            finite(&format!("chasers[{i}]"), p)?;
            finite(
                &format!("chaser_velocities[{i}]"),
                &self.chaser_velocities[i],
            )?;
        }
        for (i, p) in self.obstacles.iter().enumerate() {
            finite(&format!("obstacles[{i}]"), p)?;
        }
        finite("target", &self.target)?;
        finite("target_velocity", &self.target_velocity)?;
        for (s, step) in self.actions.iter().enumerate() {
            for (i, a) in step.iter().enumerate() {
                for (k, v) in a.iter().enumerate() {
                    if !(-1.0..=1.0).contains(v) {
                        return Err(Error::Input(format!(
                            "actions[{s}][{i}][{k}] = {v} is outside [-1, 1]"
                        )));
                    }
                }
            }
        }
        Ok(())
    }
}

/// Parses, validates and plays a script given as JSON.
pub fn run_json(text: &str) -> Result<RolloutOutput> {
    let input: RolloutInput = from_json_with_path(text, Error::Input)?;
    run(&input)
}

/// Plays a script.
pub fn run(input: &RolloutInput) -> Result<RolloutOutput> {
    input.validate()?;
    let mut cfg = Config::default();
    cfg.world.dynamics = input.dynamics;
    cfg.task.target = TargetBehaviour::External;
    cfg.task.criterion = input.criterion;
    cfg.task.episode_len = input.actions.len().max(1);
    let mut sc = Scenario::new(&cfg);
    let v = |p: [f64; 2]| DVec2::new(p[0], p[1]);
    for i in 0..N_CHASERS {
        sc.world
            .place_mover_vel(i, v(input.chasers[i]), v(input.chaser_velocities[i]));
    }
    sc.world
        .place_mover_vel(TARGET, v(input.target), v(input.target_velocity));
    sc.world.obstacles = vec![v(input.obstacles[0]), v(input.obstacles[1])];
    // The external target draws nothing; the generator is here because `step` takes one.
    let mut rng = Rng::new(0);
    let mut steps = Vec::with_capacity(input.actions.len());
    for a in &input.actions {
        let out = sc.step(&[a[0], a[1], a[2]], Some(a[TARGET]), &mut rng);
        let m = &sc.world.movers;
        let xy = |p: DVec2| [p.x, p.y];
        steps.push(RolloutStep {
            chasers: std::array::from_fn(|i| xy(m[i].pos)),
            chaser_velocities: std::array::from_fn(|i| xy(m[i].vel)),
            target: xy(m[TARGET].pos),
            target_velocity: xy(m[TARGET].vel),
            rewards: std::array::from_fn(|i| out.rewards[i].extrinsic()),
            searched: std::array::from_fn(|i| out.searched[i]),
            terminated: out.terminated,
        });
    }
    Ok(RolloutOutput { steps })
}
