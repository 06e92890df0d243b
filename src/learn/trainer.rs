//! The training loop as a resumable state machine, read top to bottom as CleanRL would:
//! act with noise, step the world, store the transition (MADDPG-E: hold the episode until its
//! emotion coefficient is known), update every `update_every` steps after the warm-up, and
//! finish each episode into a metric row.
//!
//! [`Trainer::run`] takes a budget of environment steps, so a web worker can train in small
//! chunks and yield between them; the CLI simply calls it until [`Trainer::finished`].
//!
//! ```
//! use maddpg_e::config::Config;
//! use maddpg_e::trainer::Trainer;
//! let mut cfg = Config::preset("touch").unwrap();
//! cfg.train.episodes = 2;
//! let mut tr = Trainer::new(cfg).unwrap();
//! while !tr.finished() {
//!     tr.run(30).unwrap();
//! }
//! let rows = tr.take_rows();
//! assert_eq!(rows.len(), 2);
//! assert_eq!(rows[0].episode, 1);
//! ```

use crate::config::{Algorithm, Config, Engine, TargetBehaviour, Timing};
use crate::env::emotion::Emotion;
use crate::env::frame::push_frame;
use crate::env::obs::{obs_dim, observe};
use crate::env::scenario::Scenario;
use crate::error::Result;
use crate::learn::icm::Icm;
use crate::learn::maddpg::{action_pairs, Losses, Maddpg};
use crate::learn::metrics::MetricRow;
use crate::learn::prey::{observe_prey, prey_obs_dim, prey_reward, Prey};
use crate::learn::replay::Replay;
use crate::rng::Rng;

mod explore;
mod restore;
mod returns;

use returns::Pending;

/// The replay buffer `cfg` trains from: with labels for `train.dagger`.
fn empty_replay(cfg: &Config) -> Replay {
    let (capacity, team) = (cfg.train.replay_capacity, cfg.team());
    match cfg.train.dagger > 0.0 {
        true => Replay::with_labels(capacity, team),
        false => Replay::new(capacity, team),
    }
}

/// Sums over the running episode.
#[derive(Default)]
struct EpisodeSums {
    /// Sum over steps of the team mean of the extrinsic reward.
    ext: f64,
    /// Sum over steps of the team mean of r_e (what eq. 13 scales).
    env: f64,
    /// Sum over steps of the team mean of the ICM bonus.
    bonus: f64,
    losses: Losses,
    icm_loss: f64,
    updates: usize,
    /// The coefficient of r_e under `causal` timing, fixed when the episode starts.
    causal_c: f64,
    sigma: f64,
}

pub use crate::env::evaluate::Evaluation;

/// Everything a training run owns.
pub struct Trainer {
    pub cfg: Config,
    rng: Rng,
    sc: Scenario,
    pub agents: Maddpg,
    pub icm: Option<Icm>,
    /// The learned target's DDPG learner (`task.target = learned`).
    pub prey: Option<Prey>,
    /// The learned target's current observation.
    prey_obs: Vec<f32>,
    pub emotion: Emotion,
    replay: Replay,
    obs: Vec<f32>,
    pending: Vec<Pending>,
    sums: EpisodeSums,
    /// The chasers' exploration noise of the last step (`train.noise_corr`).
    noise: Vec<f64>,
    /// Episodes finished.
    episode: usize,
    total_steps: usize,
    updates: usize,
    rows: Vec<MetricRow>,
    /// The last step's outcome, for frames (masks of searched and colliding chasers).
    last: Option<crate::env::scenario::StepOutcome>,
    /// Config changes waiting for the next episode to start.
    pending_cfg: Option<Config>,
    /// The last episode has finished and the next has not started: the one point at which a
    /// snapshot is taken, since nothing of a running episode needs saving there.
    between_episodes: bool,
}

impl Trainer {
    /// A run for `cfg` (validated here), seeded by `cfg.train.seed`.
    pub fn new(cfg: Config) -> Result<Trainer> {
        cfg.validate()?;
        let mut rng = Rng::new(cfg.train.seed);
        let team = cfg.team();
        let agents = Maddpg::new(&cfg.train, team, &mut rng)?;
        let icm = match cfg.train.algorithm {
            Algorithm::MaddpgIcm => {
                let fast = cfg.train.engine == Engine::Fast && cfg.train.icm.fast;
                Some(Icm::new(&cfg.train.icm, team, fast, &mut rng)?)
            }
            _ => None,
        };
        // Drawn after everything else, so that runs without it keep their random stream.
        let prey = match cfg.task.target {
            TargetBehaviour::Learned => Some(Prey::new(&cfg.train, team, &mut rng)?),
            _ => None,
        };
        let emotion = Emotion::new(
            cfg.emotion,
            cfg.reward.search_bonus,
            cfg.reward.obstacle_penalty,
        );
        let mut tr = Trainer {
            sc: Scenario::new(&cfg),
            replay: empty_replay(&cfg),
            rng,
            agents,
            icm,
            prey,
            prey_obs: vec![0.0; prey_obs_dim(team)],
            emotion,
            obs: vec![0.0; team.chasers * obs_dim(team)],
            pending: Vec::new(),
            sums: EpisodeSums::default(),
            noise: Vec::new(),
            episode: 0,
            total_steps: 0,
            updates: 0,
            rows: Vec::new(),
            last: None,
            pending_cfg: None,
            between_episodes: false,
            cfg,
        };
        tr.start_episode();
        Ok(tr)
    }

    /// Episodes finished so far.
    pub fn episodes_done(&self) -> usize {
        self.episode
    }

    /// Environment steps taken so far.
    pub fn total_steps(&self) -> usize {
        self.total_steps
    }

    /// Update rounds run so far.
    pub fn updates(&self) -> usize {
        self.updates
    }

    /// Whether `train.episodes` episodes have finished.
    pub fn finished(&self) -> bool {
        self.episode >= self.cfg.train.episodes
    }

    /// The rows finished since the last call.
    pub fn take_rows(&mut self) -> Vec<MetricRow> {
        std::mem::take(&mut self.rows)
    }

    /// Changes the emotion weights, the reward terms, the noise or the learning rates from the
    /// next episode on (the page's sliders). The new config is validated first; on error
    /// nothing changes. Other fields (world, task, sizes) need a new trainer and are ignored.
    pub fn update_config(&mut self, cfg: Config) -> Result<()> {
        cfg.validate()?;
        self.pending_cfg = Some(cfg);
        Ok(())
    }

    fn apply_config(&mut self, cfg: Config) {
        self.emotion.cfg = cfg.emotion;
        self.agents
            .set_learning_rates(cfg.train.actor_lr, cfg.train.critic_lr);
        self.cfg.emotion = cfg.emotion;
        self.cfg.reward = cfg.reward;
        self.cfg.train.noise_start = cfg.train.noise_start;
        self.cfg.train.noise_end = cfg.train.noise_end;
        self.cfg.train.actor_lr = cfg.train.actor_lr;
        self.cfg.train.critic_lr = cfg.train.critic_lr;
        self.sc.cfg.reward = cfg.reward;
    }

    fn start_episode(&mut self) {
        if let Some(cfg) = self.pending_cfg.take() {
            self.apply_config(cfg);
        }
        self.sc.reset(&mut self.rng);
        self.last = None;
        observe(&self.sc, &mut self.obs);
        observe_prey(&self.sc, &mut self.prey_obs);
        self.sums = EpisodeSums {
            causal_c: self.emotion.causal_coefficient(),
            sigma: self.noise_sigma(),
            ..EpisodeSums::default()
        };
        self.pending.clear();
    }

    /// Takes up to `max_steps` environment steps (fewer if training ends); returns how many.
    pub fn run(&mut self, max_steps: usize) -> Result<usize> {
        let mut done = 0;
        while done < max_steps && !self.finished() {
            self.step()?;
            done += 1;
        }
        Ok(done)
    }

    /// Steps until the running episode ends (or training does); returns the steps taken.
    pub fn run_episode(&mut self) -> Result<usize> {
        let mut done = 0;
        while !self.finished() {
            self.step()?;
            done += 1;
            if self.between_episodes {
                break;
            }
        }
        Ok(done)
    }

    /// Whether the trainer stands between two episodes, where [`Trainer::snapshot`] works.
    pub fn between_episodes(&self) -> bool {
        self.between_episodes
    }

    /// One environment step, and an update round when one is due.
    fn step(&mut self) -> Result<()> {
        // The next episode starts on its first step (the same draws in the same order as
        // starting it right after the last one ended).
        if self.between_episodes {
            self.between_episodes = false;
            self.start_episode();
        }
        let (act, label) = self.act()?;
        let actions = action_pairs(&act);
        // The learned target acts like a chaser: its actor plus the same noise, clipped.
        let target_act = match &self.prey {
            Some(prey) => {
                let a = prey.act(&self.prey_obs)?;
                Some(a.map(|x| (x as f64 + self.sums.sigma * self.rng.normal()).clamp(-1.0, 1.0)))
            }
            None => None,
        };
        let out = self.sc.step(&actions, target_act, &mut self.rng);
        self.last = Some(out);
        if let (Some(prey), Some(a)) = (self.prey.as_mut(), target_act) {
            let mut next = vec![0.0; self.prey_obs.len()];
            observe_prey(&self.sc, &mut next);
            let a = a.map(|x| x as f32);
            prey.push(
                &self.prey_obs,
                a,
                prey_reward(&self.sc),
                &next,
                out.terminated,
            );
            self.prey_obs = next;
        }
        let mut next = vec![0.0; self.obs.len()];
        observe(&self.sc, &mut next);
        self.total_steps += 1;

        let n = actions.len();
        let ext: Vec<f64> = out.rewards[..n].iter().map(|r| r.extrinsic()).collect();
        let env: Vec<f64> = out.rewards[..n].iter().map(|r| r.env()).collect();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / n as f64;
        self.sums.ext += mean(&ext);
        self.sums.env += mean(&env);

        self.store_step(&act, label, &next, (ext, env), out.terminated)?;

        // openai/maddpg: one round every `update_every` steps once the buffer holds enough.
        let t = &self.cfg.train;
        if self.total_steps.is_multiple_of(t.update_every) && self.replay.len() >= t.learning_starts
        {
            self.update()?;
        }

        self.obs = next;
        if out.terminated || out.truncated {
            self.finish_episode();
            self.between_episodes = true;
        }
        Ok(())
    }

    fn update(&mut self) -> Result<()> {
        let t = &self.cfg.train;
        let mut batch = self.replay.sample(t.batch_size, &mut self.rng);
        if t.demo_bc > 0.0 {
            // train.demo_bc: demonstrations join the batch once they are all stored.
            self.replay
                .sample_kept(&mut batch, t.demo_batch, &mut self.rng);
        }
        let losses = self.agents.update_round(&batch)?;
        if let Some(icm) = self.icm.as_mut() {
            self.sums.icm_loss += icm.update(&batch, self.cfg.train.grad_clip)?;
        }
        // The learned target updates on the chasers' schedule, from its own buffer.
        if let Some(prey) = self.prey.as_mut() {
            prey.update(&mut self.rng)?;
        }
        self.sums.losses += losses;
        self.sums.updates += 1;
        self.updates += 1;
        Ok(())
    }

    /// Eqs. 10-14 for the episode, the held transitions relabelled and stored, and its row.
    fn finish_episode(&mut self) {
        let counts = self.sc.tally.counts();
        let em = self.emotion.finish_episode(&counts);
        let alg = self.cfg.train.algorithm;
        // The coefficient of r_e in this episode: eq. 13's 1 in episode 1, then C_m (relabel)
        // or C_{m-1} (causal). Other algorithms compute H, E and C but do not use them.
        let coef = match (alg, self.cfg.emotion.timing) {
            (Algorithm::MaddpgE, Timing::Relabel) => em.relabel_coefficient(),
            (Algorithm::MaddpgE, Timing::Causal) => self.sums.causal_c,
            _ => 0.0,
        };
        self.store_held(coef);
        if self.cfg.train.demo_bc > 0.0 && self.episode + 1 == self.cfg.train.demo_episodes {
            // The last demonstration is stored: keep them all (train.demo_bc).
            self.replay.protect();
        }
        let s = &self.sums;
        let steps = self.sc.tally.steps.max(1);
        let intrinsic_total = match alg {
            Algorithm::MaddpgE => coef * s.env,
            Algorithm::MaddpgIcm => s.bonus,
            Algorithm::Maddpg => 0.0,
        };
        let per_update = |x: f64| {
            if s.updates > 0 {
                x / s.updates as f64
            } else {
                f64::NAN
            }
        };
        let dt = self.cfg.world.dt;
        let t_len = self.cfg.task.episode_len;
        let success = self.sc.tally.success_step;
        self.episode += 1;
        self.rows.push(MetricRow {
            episode: self.episode,
            algorithm: alg,
            experiment: self.cfg.task.start,
            seed: self.cfg.train.seed,
            return_total: s.ext + intrinsic_total,
            return_ext: s.ext,
            score: if success.is_some() { 5.0 } else { 0.0 },
            search_time: success.unwrap_or(t_len) as f64 * dt,
            steps: self.sc.tally.steps,
            collisions: self.sc.tally.collisions,
            k_joy: counts.k_joy,
            k_sad: counts.k_sad,
            k_fear: counts.k_fear,
            r_sad: counts.r_sad,
            h_change: em.h_change,
            h: em.h,
            e: em.e,
            c_raw: em.c_raw,
            c: em.c,
            intrinsic_mean: intrinsic_total / steps as f64,
            critic_loss: per_update(s.losses.critic),
            actor_loss: per_update(s.losses.actor),
            icm_loss: if self.icm.is_some() {
                per_update(s.icm_loss)
            } else {
                f64::NAN
            },
            noise_sigma: s.sigma,
            closest: self.sc.tally.closest,
            blocked: self.sc.tally.blocked,
            q_mean: per_update(s.losses.q_mean),
            reward_abs: per_update(s.losses.reward_abs),
            critic_grad: per_update(s.losses.critic_grad),
            actor_grad: per_update(s.losses.actor_grad),
        });
    }

    /// Greedy episodes (no noise) on a copy of the task, drawing starts and the target's noise
    /// from `Rng::new(seed)`; training state is not touched.
    pub fn evaluate(&self, episodes: usize, seed: u64, with_frames: bool) -> Result<Evaluation> {
        let chasers = |_: &Scenario, obs: &[f32]| Ok(action_pairs(&self.agents.act(obs)?));
        // A learned target plays its final actor, without noise, as the chasers do.
        let target = |sc: &Scenario| match &self.prey {
            Some(prey) => {
                let mut o = vec![0.0; prey_obs_dim(sc.world.counts())];
                observe_prey(sc, &mut o);
                Ok(Some(prey.act(&o)?.map(|x| x as f64)))
            }
            None => Ok(None),
        };
        crate::env::evaluate::evaluate_against(
            &self.cfg,
            episodes,
            seed,
            with_frames,
            chasers,
            target,
        )
    }

    /// The running training episode's current state as one frame (the page's watch mode).
    pub fn frame(&self) -> Vec<f32> {
        let mut f = Vec::with_capacity(crate::env::frame::frame_len(self.cfg.team()));
        push_frame(&self.sc, self.episode + 1, self.last.as_ref(), &mut f);
        f
    }

    /// The task being trained on.
    pub fn scenario(&self) -> &Scenario {
        &self.sc
    }

    /// Every learned parameter by checkpoint name.
    pub fn named_vars(&self) -> Vec<(String, candle_core::Var)> {
        let mut v = self.agents.named_vars();
        if let Some(icm) = &self.icm {
            v.extend(icm.named_vars());
        }
        if let Some(prey) = &self.prey {
            v.extend(prey.named_vars());
        }
        v
    }
}
