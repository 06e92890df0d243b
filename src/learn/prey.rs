//! The learned target (`task.target = learned`): a DDPG prey trained beside the chasers, as
//! openai/maddpg trains simple_tag's good agent with `--good-policy ddpg` — an actor on its own
//! observation and a local critic `Q(o, a)` on its own observation and action, with the same
//! network sizes, learning rates, gamma, tau, batch, clipping and noise as the chasers.
//!
//! Its reward is MPE's for simple_tag's good agent (`shape = False`): -10 for each chaser that
//! touches it, and for each coordinate x of its position `-bound(|x|)` with `bound(x) = 0` below
//! 0.9, `10 (x - 0.9)` below 1 and `min(e^(2x - 2), 10)` beyond. It is the ablation of
//! docs/RESULTS.md that asks whether the calibrated scripted target is what makes the task hard.
//!
//! Its observation ([`prey_obs_dim`] values, 15 in the paper's world), MPE's good-agent observation
//! in our body model (for 3 chasers and 2 obstacles; `2 m` and `2 n` values for others):
//!
//! | offset | len | field |
//! |---|---|---|
//! | 0 | 2 | own heading (cos, sin) |
//! | 2 | 1 | own speed / its max speed |
//! | 3 | 2 | own position |
//! | 5 | 4 | the 2 obstacles' positions, relative to self |
//! | 9 | 6 | the 3 chasers' positions, relative to self |
//!
//! ```
//! use maddpg_e::config::{Config, TargetBehaviour};
//! use maddpg_e::prey::{prey_reward, observe_prey, prey_obs_dim};
//! use maddpg_e::rng::Rng;
//! use maddpg_e::scenario::Scenario;
//! let mut cfg = Config::default();
//! cfg.task.target = TargetBehaviour::Learned;
//! let mut sc = Scenario::new(&cfg);
//! sc.reset(&mut Rng::new(1)); // fixed1: nobody touches the target, which is inside 0.9
//! assert_eq!(prey_reward(&sc), 0.0);
//! let mut o = vec![0.0; prey_obs_dim(cfg.world.counts())];
//! observe_prey(&sc, &mut o);
//! assert_eq!(&o[3..5], &[sc.world.movers[3].pos.x as f32, sc.world.movers[3].pos.y as f32]);
//! ```

use candle_core::{Device, Tensor, Var};
use candle_nn::VarMap;

use crate::config::TrainConfig;
use crate::env::scenario::Scenario;
use crate::env::world::Team;
use crate::error::{Error, Result};
use crate::learn::adam::Adam;
use crate::learn::nets::{
    clip_grad_norm, copy_vars, init_mlp, mlp_in, soft_update, sorted_vars, BatchedMlp,
};
use crate::learn::replay::{Replay, Transition, ACT_DIM};
use crate::rng::Rng;

/// Length of the prey's observation: `5 + 2 m + 2 n` (15 in the paper's world).
pub fn prey_obs_dim(team: Team) -> usize {
    5 + 2 * team.obstacles + 2 * team.chasers
}

/// Writes the prey's observation (the table above) into `out` ([`prey_obs_dim`] floats).
pub fn observe_prey(sc: &Scenario, out: &mut [f32]) {
    let w = &sc.world;
    let me = *w.target();
    let mut v = vec![
        me.dir.x,
        me.dir.y,
        me.speed / w.cfg.target.max_speed,
        me.pos.x,
        me.pos.y,
    ];
    for ob in &w.obstacles {
        v.extend([ob.x - me.pos.x, ob.y - me.pos.y]);
    }
    for c in w.chasers() {
        v.extend([c.pos.x - me.pos.x, c.pos.y - me.pos.y]);
    }
    debug_assert_eq!(v.len(), out.len());
    for (o, x) in out.iter_mut().zip(v) {
        *o = x as f32;
    }
}

/// MPE simple_tag's good-agent reward in the current state (see the module's text).
pub fn prey_reward(sc: &Scenario) -> f64 {
    let w = &sc.world;
    let me = *w.target();
    let touch = w.cfg.chaser.radius + w.cfg.target.radius;
    let caught = w
        .chasers()
        .iter()
        .filter(|c| c.pos.distance(me.pos) < touch)
        .count();
    let bound = |x: f64| {
        if x < 0.9 {
            0.0
        } else if x < 1.0 {
            (x - 0.9) * 10.0
        } else {
            (2.0 * x - 2.0).exp().min(10.0)
        }
    };
    -10.0 * caught as f64 - bound(me.pos.x.abs()) - bound(me.pos.y.abs())
}

fn mlp(vm: &VarMap, prefix: &str, dims: &[usize]) -> Result<BatchedMlp> {
    mlp_in(vm, prefix, 1, dims)
}

fn vars(vm: &VarMap) -> Vec<Var> {
    sorted_vars(vm).into_iter().map(|(_, v)| v).collect()
}

/// The prey's networks, optimizers and replay buffer.
pub struct Prey {
    cfg: TrainConfig,
    /// Floats of its observation.
    od: usize,
    actor_vm: VarMap,
    critic_vm: VarMap,
    target_actor_vm: VarMap,
    target_critic_vm: VarMap,
    actor: BatchedMlp,
    critic: BatchedMlp,
    target_actor: BatchedMlp,
    target_critic: BatchedMlp,
    pub actor_opt: Adam,
    pub critic_opt: Adam,
    /// Its own transitions: one agent's layout of the chasers' [`Replay`] ring.
    replay: Replay,
}

impl Prey {
    /// A prey with fresh networks (drawn from `rng`) and the chasers' hyperparameters.
    pub fn new(cfg: &TrainConfig, team: Team, rng: &mut Rng) -> Result<Prey> {
        let od = prey_obs_dim(team);
        let ad = [od, cfg.hidden, cfg.hidden, ACT_DIM];
        let cd = [od + ACT_DIM, cfg.hidden, cfg.hidden, 1];
        let actor_vm = VarMap::new();
        init_mlp(&actor_vm, "prey_actor", 1, &ad, rng)?;
        let critic_vm = VarMap::new();
        init_mlp(&critic_vm, "prey_critic", 1, &cd, rng)?;
        let (target_actor_vm, target_critic_vm) = (copy_vars(&actor_vm)?, copy_vars(&critic_vm)?);
        Ok(Prey {
            cfg: *cfg,
            od,
            replay: Replay::with_layout(cfg.replay_capacity, 1, od),
            actor: mlp(&actor_vm, "prey_actor", &ad)?,
            critic: mlp(&critic_vm, "prey_critic", &cd)?,
            target_actor: mlp(&target_actor_vm, "prey_actor", &ad)?,
            target_critic: mlp(&target_critic_vm, "prey_critic", &cd)?,
            actor_opt: Adam::new(vars(&actor_vm), cfg.actor_lr)?,
            critic_opt: Adam::new(vars(&critic_vm), cfg.critic_lr)?,
            actor_vm,
            critic_vm,
            target_actor_vm,
            target_critic_vm,
        })
    }

    /// The actor's deterministic action, in [-1, 1]^2.
    pub fn act(&self, obs: &[f32]) -> Result<[f32; 2]> {
        let x = Tensor::from_slice(obs, (1, 1, self.od), &Device::Cpu)?;
        let a: Vec<f32> = self.actor.forward(&x)?.tanh()?.flatten_all()?.to_vec1()?;
        Ok([a[0], a[1]])
    }

    /// Transitions stored.
    pub fn len(&self) -> usize {
        self.replay.len()
    }

    /// Whether no transition is stored.
    pub fn is_empty(&self) -> bool {
        self.replay.is_empty()
    }

    /// Stores one transition.
    pub fn push(&mut self, obs: &[f32], act: [f32; 2], rew: f64, next: &[f32], terminated: bool) {
        self.replay.push(&Transition {
            obs,
            act: &act,
            rew: &[rew as f32],
            next_obs: next,
            terminated,
        });
    }

    /// One DDPG round on a batch drawn uniformly with replacement: the critic on
    /// `y = r + gamma (1 - terminated) Q'(o', mu'(o'))`, the actor on `-Q(o, mu(o))` plus the
    /// chasers' pre-tanh penalty, then the soft target updates. Returns the critic's loss.
    pub fn update(&mut self, rng: &mut Rng) -> Result<f64> {
        if self.is_empty() {
            return Err(Error::Input("the prey's replay buffer is empty".into()));
        }
        let (bs, d) = (self.cfg.batch_size, self.od);
        let b = self.replay.sample(bs, rng);
        let dev = &Device::Cpu;
        let t = |v: &[f32], w: usize| Tensor::from_slice(v, (1, bs, w), dev);
        let (obs, act, rew) = (t(&b.obs, d)?, t(&b.act, ACT_DIM)?, t(&b.rew, 1)?);
        let (next, not_done) = (t(&b.next_obs, d)?, t(&b.terminated, 1)?.affine(-1.0, 1.0)?);

        let next_act = self.target_actor.forward(&next)?.tanh()?;
        let q_next = self
            .target_critic
            .forward(&Tensor::cat(&[&next, &next_act], 2)?)?;
        let y = (rew + (q_next.mul(&not_done)? * self.cfg.gamma)?)?.detach();
        let q = self.critic.forward(&Tensor::cat(&[&obs, &act], 2)?)?;
        let critic_loss = (q - y)?.sqr()?.mean_all()?;
        let mut grads = critic_loss.backward()?;
        let critic_vars = vars(&self.critic_vm);
        clip_grad_norm(&mut grads, &critic_vars, self.cfg.grad_clip)?;
        self.critic_opt.step(&grads)?;

        let pre = self.actor.forward(&obs)?;
        let q = self
            .critic
            .forward(&Tensor::cat(&[&obs, &pre.tanh()?], 2)?)?;
        let actor_loss =
            ((q.mean_all()? * -1.0)? + (pre.sqr()?.mean_all()? * self.cfg.actor_reg)?)?;
        let mut grads = actor_loss.backward()?;
        let actor_vars = vars(&self.actor_vm);
        clip_grad_norm(&mut grads, &actor_vars, self.cfg.grad_clip)?;
        self.actor_opt.step(&grads)?;

        soft_update(&self.actor_vm, &self.target_actor_vm, self.cfg.tau)?;
        soft_update(&self.critic_vm, &self.target_critic_vm, self.cfg.tau)?;
        Ok(critic_loss.to_scalar::<f32>()? as f64)
    }

    /// Every parameter by checkpoint name (`prey_actor.*`, `prey_critic.*`, `target.prey_*`).
    pub fn named_vars(&self) -> Vec<(String, Var)> {
        let nets = [
            ("", &self.actor_vm),
            ("", &self.critic_vm),
            ("target.", &self.target_actor_vm),
            ("target.", &self.target_critic_vm),
        ];
        nets.iter()
            .flat_map(|(p, vm)| {
                sorted_vars(vm)
                    .into_iter()
                    .map(move |(n, v)| (format!("{p}{n}"), v))
            })
            .collect()
    }

    /// The replay buffer's records, flat, and the record written next (for snapshots).
    pub fn replay_raw(&self) -> (&[f32], usize) {
        self.replay.raw()
    }

    /// The length of one replay record.
    pub fn record_len(&self) -> usize {
        self.replay.record_len()
    }

    /// Restores the replay buffer from [`Prey::replay_raw`]'s parts.
    pub fn restore_replay(&mut self, data: Vec<f32>, next: usize) -> Result<()> {
        let empty = Replay::with_layout(self.cfg.replay_capacity, 1, self.od);
        self.replay = Replay::from_raw(empty, data, next).map_err(|e| match e {
            Error::Checkpoint(m) => Error::Checkpoint(format!("the prey's {m}")),
            other => other,
        })?;
        Ok(())
    }
}
