//! Exploration (SPEC 4): the actors' deterministic actions plus Gaussian noise whose sigma
//! decays linearly, optionally correlated in time (`train.noise_corr`), clipped to [-1, 1]; and
//! the opt-in scripted teacher's actions (`train.demo_episodes`, `train.dagger`'s labels: not in
//! the paper).

use super::Trainer;
use crate::env::scripted::Policy;
use crate::error::Result;

impl Trainer {
    /// SPEC 4: sigma decays linearly from noise_start to noise_end over the first
    /// `noise_decay` of the episodes.
    pub(super) fn noise_sigma(&self) -> f64 {
        let t = &self.cfg.train;
        let span = t.noise_decay * t.episodes as f64;
        let frac = if span > 0.0 {
            (self.episode as f64 / span).min(1.0)
        } else {
            1.0
        };
        t.noise_start + (t.noise_end - t.noise_start) * frac
    }

    /// This step's joint action (flat, chaser after chaser) and its label for `train.dagger`
    /// (empty without): the same draws from the one RNG in the same order every time.
    pub(super) fn act(&mut self) -> Result<(Vec<f32>, Vec<f32>)> {
        // Act: the actors' deterministic action plus Gaussian noise, clipped to [-1, 1]; in
        // the first `demo_episodes` the `demo_policy` script's action instead of the actors'.
        let demo = self.episode < self.cfg.train.demo_episodes;
        let sigma = self.sums.sigma;
        // train.dagger: the script's action for this state, stored as the step's label.
        let script = (demo || self.replay.labelled()).then(|| {
            let acts = Policy::from(self.cfg.train.demo_policy).actions(&self.sc);
            acts.iter()
                .flatten()
                .map(|&a| a as f32)
                .collect::<Vec<f32>>()
        });
        let label = match (self.replay.labelled(), &script) {
            (true, Some(s)) => s.clone(),
            _ => Vec::new(),
        };
        let mut act = match script {
            Some(acts) if demo => acts,
            _ => self.agents.act(&self.obs)?,
        };
        let rho = self.cfg.train.noise_corr;
        if rho == 0.0 {
            for a in &mut act {
                *a = (*a as f64 + sigma * self.rng.normal()).clamp(-1.0, 1.0) as f32;
            }
        } else {
            // train.noise_corr: AR(1) noise with spread sigma, fresh at the episode's first step.
            let fresh = self.sc.t == 0;
            self.noise.resize(act.len(), 0.0);
            let keep = (1.0 - rho * rho).sqrt();
            for (a, n) in act.iter_mut().zip(&mut self.noise) {
                let e = sigma * self.rng.normal();
                *n = if fresh { e } else { rho * *n + keep * e };
                *a = (*a as f64 + *n).clamp(-1.0, 1.0) as f32;
            }
        }
        Ok((act, label))
    }
}
