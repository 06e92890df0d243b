//! What the critics learn from, and when it is stored (SPEC 2-3): the team mean R(t) or each
//! chaser's R_i(t), plus the intrinsic part; under MADDPG-E's `relabel` timing the episode's
//! transitions wait until C_m is known (eq. 13), the others are stored at once.

use super::Trainer;
use crate::config::{Algorithm, RewardMode, Timing};
use crate::error::Result;
use crate::learn::replay::Transition;

/// A transition of the running episode, kept aside until C_m is known (`relabel` timing).
pub(super) struct Pending {
    obs: Vec<f32>,
    act: Vec<f32>,
    /// The script's action for `obs` (`train.dagger`); empty without.
    label: Vec<f32>,
    next: Vec<f32>,
    ext: Vec<f64>,
    env: Vec<f64>,
    terminated: bool,
}

impl Trainer {
    /// Stores one step's transition, or holds it to the episode's end: `ext` and `env` are each
    /// chaser's extrinsic reward and r_e (what eq. 13 scales).
    pub(super) fn store_step(
        &mut self,
        act: &[f32],
        label: Vec<f32>,
        next: &[f32],
        (ext, env): (Vec<f64>, Vec<f64>),
        terminated: bool,
    ) -> Result<()> {
        let n = ext.len();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / n as f64;
        let relabel = self.cfg.train.algorithm == Algorithm::MaddpgE
            && self.cfg.emotion.timing == Timing::Relabel;
        // Everything but eq. 13 under `relabel` (whose C_m waits for the episode's end).
        let intrinsic: Option<Vec<f64>> = match self.cfg.train.algorithm {
            Algorithm::MaddpgE if relabel => None,
            // eq. 13 with C_{m-1} (causal timing)
            Algorithm::MaddpgE => Some(env.iter().map(|e| self.sums.causal_c * e).collect()),
            Algorithm::MaddpgIcm => {
                let icm = self.icm.as_ref().expect("maddpg-icm has its module");
                let b = icm.bonus(&self.obs, act, next)?;
                let b: Vec<f64> = b.iter().map(|&x| x as f64).collect();
                self.sums.bonus += mean(&b);
                Some(b)
            }
            Algorithm::Maddpg => Some(vec![0.0; n]),
        };
        match intrinsic {
            // Stored now: one-step returns whose reward is known.
            Some(intrinsic) => {
                let rew = self.critic_rewards(&ext, &env, &intrinsic);
                let t = Transition {
                    obs: &self.obs,
                    act,
                    rew: &rew,
                    next_obs: next,
                    terminated,
                };
                self.replay.push_labelled(&t, &label);
            }
            // Kept aside to the episode's end: C_m is known only then.
            None => self.pending.push(Pending {
                obs: self.obs.clone(),
                act: act.to_vec(),
                label,
                next: next.to_vec(),
                ext,
                env,
                terminated,
            }),
        }
        Ok(())
    }

    /// Stores the episode's held transitions, r_e scaled by `coef` (eq. 13's C_m under
    /// `relabel`) as their intrinsic part.
    pub(super) fn store_held(&mut self, coef: f64) {
        let pending = std::mem::take(&mut self.pending);
        let rews: Vec<Vec<f32>> = pending
            .iter()
            .map(|p| {
                let intrinsic: Vec<f64> = p.env.iter().map(|e| coef * e).collect();
                self.critic_rewards(&p.ext, &p.env, &intrinsic)
            })
            .collect();
        self.store_returns(&pending, &rews);
    }

    /// Stores the episode's held transitions, each with the critics' rewards `rews[t]`.
    fn store_returns(&mut self, pending: &[Pending], rews: &[Vec<f32>]) {
        for (p, rew) in pending.iter().zip(rews) {
            let t = Transition {
                obs: &p.obs,
                act: &p.act,
                rew,
                next_obs: &p.next,
                terminated: p.terminated,
            };
            self.replay.push_labelled(&t, &p.label);
        }
    }

    /// What each critic learns from (SPEC 2): the team mean R(t) for all, or each its own R_i;
    /// `reward.env_gain` g counts r_e g times (eq. 5: g = 1, `ext` holds it once).
    fn critic_rewards(&self, ext: &[f64], env: &[f64], intrinsic: &[f64]) -> Vec<f32> {
        let n = ext.len();
        let extra = self.cfg.reward.env_gain - 1.0;
        let total: Vec<f64> = (0..n)
            .map(|k| ext[k] + extra * env[k] + intrinsic[k])
            .collect();
        match self.cfg.reward.mode {
            RewardMode::Team => vec![(total.iter().sum::<f64>() / n as f64) as f32; n],
            RewardMode::Individual => total.iter().map(|&x| x as f32).collect(),
        }
    }
}
