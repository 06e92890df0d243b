//! MADDPG (Lowe et al. 2017; the paper's eqs. 1-3 and 7-9) for the three chasers, batched.
//!
//! Per chaser an actor `mu_i(o_i)`: obs -> 64 -> 64 -> 2 (ReLU, tanh out) and a centralised
//! critic `Q_i(o_1..o_N, a_1..a_N)`: -> 64 -> 64 -> 1, each with a target copy. One update round:
//!
//! 1. critic (eq. 8): `y = R + gamma (1 - terminated) Q'_i(o', mu'_1(o'_1), .., mu'_N(o'_N))`,
//!    loss `mean (y - Q_i(o, a))^2`; truncation is not termination, so it is not masked;
//! 2. actor (eq. 7): loss `-mean Q_i(o, a_1..mu_i(o_i)..a_N) + 1e-3 mean(pre-tanh^2)`;
//! 3. eq. 9: soft target updates with tau.
//!
//! Adam is [`crate::learn::adam::Adam`] (candle's `AdamW` arithmetic with no weight decay);
//! gradients are clipped to norm 0.5 per variable and chaser, as in openai/maddpg. All three
//! chasers' networks live in one batched tensor per layer, so each step above is a few tensor
//! operations for all of them.

use candle_core::{Device, Tensor, Var, D};
use candle_nn::VarMap;

use crate::learn::adam::Adam;

use crate::config::{Engine, TrainConfig};
use crate::env::obs::obs_dim;
use crate::env::world::Team;
use crate::error::Result;
use crate::learn::fastmlp::{forward, Layers, Scratch, View};
use crate::learn::nets::{
    clip_grad_norm, copy_vars, init_mlp, mlp_in, soft_update, sorted_vars, BatchedMlp,
};
use crate::learn::replay::{Batch, ACT_DIM};
use crate::rng::Rng;

mod fast;

/// Mean losses of one update round, per chaser, and what diagnoses a collapse: the scale of
/// the critics' values and rewards, and the gradient norms before clipping.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Losses {
    pub critic: f64,
    pub actor: f64,
    /// Mean Q_i(o, a) over the batch and the chasers.
    pub q_mean: f64,
    /// Mean |R| of the batch's rewards (eq. 13 scales r_e by C for MADDPG-E).
    pub reward_abs: f64,
    /// Norm of all critic gradients together, before clipping (mean over chasers).
    pub critic_grad: f64,
    /// The same for the actors.
    pub actor_grad: f64,
}

impl std::ops::AddAssign for Losses {
    /// Sums rounds' losses and diagnostics, field by field (the trainer averages them).
    fn add_assign(&mut self, o: Losses) {
        self.critic += o.critic;
        self.actor += o.actor;
        self.q_mean += o.q_mean;
        self.reward_abs += o.reward_abs;
        self.critic_grad += o.critic_grad;
        self.actor_grad += o.actor_grad;
    }
}

/// The learners of all chasers: actors, critics, their targets and optimizers.
pub struct Maddpg {
    cfg: TrainConfig,
    /// How many chasers learn (one actor and one critic each) and what they observe.
    team: Team,
    pub actor_vm: VarMap,
    pub critic_vm: VarMap,
    pub target_actor_vm: VarMap,
    pub target_critic_vm: VarMap,
    actor: BatchedMlp,
    critic: BatchedMlp,
    target_actor: BatchedMlp,
    target_critic: BatchedMlp,
    actor_vars: Vec<Var>,
    critic_vars: Vec<Var>,
    /// Plain Adam (no weight decay, as in openai/maddpg), with moments a checkpoint can hold.
    pub actor_opt: Adam,
    pub critic_opt: Adam,
    /// `[N, 1, N * 2]`: 1 on chaser i's action slots in row i (whose action the actor supplies).
    own_slots: Tensor,
    other_slots: Tensor,
    /// The actors' parameters as plain f32 for the fast engine's [`Maddpg::act`], read on first
    /// use and dropped whenever the actors change.
    actor_cache: std::cell::RefCell<Option<Layers>>,
    /// The fast engine's buffers, kept between update rounds.
    scratch: Scratch,
    /// [`Maddpg::act`]'s buffers, kept between calls (it runs at every environment step; fresh
    /// buffers are an allocation per layer and chaser).
    act_scratch: std::cell::RefCell<Scratch>,
}

/// The chasers' actions as the world takes them, one `[f64; 2]` per chaser, from the flat
/// `f32` layout [`Maddpg::act`] returns (chaser after chaser).
pub fn action_pairs(flat: &[f32]) -> Vec<[f64; 2]> {
    flat.chunks_exact(ACT_DIM)
        .map(|a| [a[0] as f64, a[1] as f64])
        .collect()
}

/// Widths of an actor for `team`'s chasers.
pub fn actor_dims(team: Team, hidden: usize) -> [usize; 4] {
    [obs_dim(team), hidden, hidden, ACT_DIM]
}

/// Widths of a centralised critic: every observation and every action in, one value out.
pub fn critic_dims(team: Team, hidden: usize) -> [usize; 4] {
    [team.chasers * (obs_dim(team) + ACT_DIM), hidden, hidden, 1]
}

impl Maddpg {
    /// Fresh networks for `team`'s chasers (one actor and one critic each) drawn from `rng`;
    /// the targets start as copies.
    pub fn new(cfg: &TrainConfig, team: Team, rng: &mut Rng) -> Result<Maddpg> {
        let n = team.chasers;
        let mlp = |vm: &VarMap, prefix: &str, dims: &[usize]| mlp_in(vm, prefix, n, dims);
        let (ad, cd) = (actor_dims(team, cfg.hidden), critic_dims(team, cfg.hidden));
        let actor_vm = VarMap::new();
        init_mlp(&actor_vm, "actor", n, &ad, rng)?;
        let critic_vm = VarMap::new();
        init_mlp(&critic_vm, "critic", n, &cd, rng)?;
        let target_actor_vm = copy_vars(&actor_vm)?;
        let target_critic_vm = copy_vars(&critic_vm)?;
        let mut own = vec![0f32; n * n * ACT_DIM];
        for i in 0..n {
            for k in 0..ACT_DIM {
                own[i * n * ACT_DIM + i * ACT_DIM + k] = 1.0;
            }
        }
        let own_slots = Tensor::from_vec(own, (n, 1, n * ACT_DIM), &Device::Cpu)?;
        let other_slots = own_slots.affine(-1.0, 1.0)?;
        let vars = |vm: &VarMap| {
            sorted_vars(vm)
                .into_iter()
                .map(|(_, v)| v)
                .collect::<Vec<_>>()
        };
        let (actor_vars, critic_vars) = (vars(&actor_vm), vars(&critic_vm));
        Ok(Maddpg {
            cfg: *cfg,
            team,
            actor: mlp(&actor_vm, "actor", &ad)?,
            critic: mlp(&critic_vm, "critic", &cd)?,
            target_actor: mlp(&target_actor_vm, "actor", &ad)?,
            target_critic: mlp(&target_critic_vm, "critic", &cd)?,
            actor_opt: Adam::new(actor_vars.clone(), cfg.actor_lr)?,
            critic_opt: Adam::new(critic_vars.clone(), cfg.critic_lr)?,
            actor_vars,
            critic_vars,
            actor_vm,
            critic_vm,
            target_actor_vm,
            target_critic_vm,
            own_slots,
            other_slots,
            actor_cache: Default::default(),
            scratch: Scratch::default(),
            act_scratch: Default::default(),
        })
    }

    /// Every chaser's deterministic action `tanh(mu_i(o_i))` for one step (`obs`: `N * OBS`),
    /// on the engine `train.engine` names.
    pub fn act(&self, obs: &[f32]) -> Result<Vec<f32>> {
        let (n, od) = (self.team.chasers, obs_dim(self.team));
        if self.cfg.engine == Engine::Candle {
            let x = Tensor::from_slice(obs, (n, 1, od), &Device::Cpu)?;
            return Ok(self.actor.forward(&x)?.tanh()?.flatten_all()?.to_vec1()?);
        }
        let mut cache = self.actor_cache.borrow_mut();
        if cache.is_none() {
            *cache = Some(Layers::read(
                &self.actor_vm,
                "actor",
                n,
                &actor_dims(self.team(), self.cfg.hidden),
            )?);
        }
        let layers = cache.as_ref().expect("filled above");
        let mut out = Vec::with_capacity(n * ACT_DIM);
        let mut s = self.act_scratch.borrow_mut(); // one set of buffers for all chasers
        for i in 0..n {
            let x = View {
                data: obs,
                offset: i * od,
                stride: od,
            };
            let t = forward(layers, i, x, 1, &mut s);
            out.extend(t.output().iter().map(|v| v.tanh()));
            s.recycle(t);
        }
        Ok(out)
    }

    /// How many chasers learn, and the size of their observations.
    pub fn team(&self) -> Team {
        self.team
    }

    /// Forgets the actors' parameters that [`Maddpg::act`] keeps between calls; call it after
    /// changing the actors' variables from outside (loading a checkpoint). Updates do it.
    pub fn actors_changed(&self) {
        *self.actor_cache.borrow_mut() = None;
    }

    /// Changes the learning rates from the next update on.
    pub fn set_learning_rates(&mut self, actor: f64, critic: f64) {
        self.actor_opt.set_learning_rate(actor);
        self.critic_opt.set_learning_rate(critic);
    }

    /// One update round on the engine `train.engine` names.
    pub fn update_round(&mut self, b: &Batch) -> Result<Losses> {
        match self.cfg.engine {
            Engine::Fast => self.update_fast(b),
            Engine::Candle => self.update(b),
        }
    }

    /// One update round on candle: every critic, every actor, then the targets.
    pub fn update(&mut self, b: &Batch) -> Result<Losses> {
        let (n, od) = (self.team.chasers, obs_dim(self.team));
        self.actors_changed();
        let dev = &Device::Cpu;
        let bs = b.size;
        let obs = Tensor::from_slice(&b.obs, (bs, n * od), dev)?;
        let next = Tensor::from_slice(&b.next_obs, (bs, n * od), dev)?;
        let act = Tensor::from_slice(&b.act, (bs, n * ACT_DIM), dev)?;
        let per_chaser = |x: &Tensor| -> Result<Tensor> {
            Ok(x.reshape((bs, n, od))?.transpose(0, 1)?.contiguous()?)
        };
        let (obs_n, next_n) = (per_chaser(&obs)?, per_chaser(&next)?);
        let rew = Tensor::from_slice(&b.rew, (bs, n), dev)?
            .t()?
            .unsqueeze(2)?; // [N, B, 1]
        let not_done = Tensor::from_slice(&b.terminated, (1, bs, 1), dev)?.affine(-1.0, 1.0)?;

        // 1. Critic, eq. 8. The bootstrap is masked on `terminated` only.
        let next_act = self.target_actor.forward(&next_n)?.tanh()?; // [N, B, 2]
        let next_act = next_act.transpose(0, 1)?.reshape((bs, n * ACT_DIM))?;
        let q_next = self
            .target_critic
            .forward(&Tensor::cat(&[&next, &next_act], 1)?.unsqueeze(0)?)?;
        let y = (rew + (q_next.broadcast_mul(&not_done)? * self.cfg.gamma)?)?.detach();
        let q = self
            .critic
            .forward(&Tensor::cat(&[&obs, &act], 1)?.unsqueeze(0)?)?;
        let q_mean = q.mean_all()?.to_scalar::<f32>()? as f64;
        let critic_loss = (q - y)?.sqr()?.mean_all()?;
        // Each critic has its own parameters: the sum of per-chaser means is N x the mean.
        let mut grads = (&critic_loss * n as f64)?.backward()?;
        let critic_grad = clip_grad_norm(&mut grads, &self.critic_vars, self.cfg.grad_clip)?;
        self.critic_opt.step(&grads)?;

        // 2. Actor, eq. 7: chaser i's action slots take mu_i(o_i), the others stay as sampled.
        let pre = self.actor.forward(&obs_n)?; // [N, B, 2]
        let mu = pre.tanh()?.repeat((1, 1, n))?; // [N, B, N * 2]
        let joint_act = act
            .unsqueeze(0)?
            .broadcast_mul(&self.other_slots)?
            .add(&mu.broadcast_mul(&self.own_slots)?)?;
        let joint_obs = obs
            .unsqueeze(0)?
            .broadcast_as((n, bs, n * od))?
            .contiguous()?;
        let q = self
            .critic
            .forward(&Tensor::cat(&[&joint_obs, &joint_act], D::Minus1)?)?;
        let actor_loss =
            ((q.mean_all()? * -1.0)? + (pre.sqr()?.mean_all()? * self.cfg.actor_reg)?)?;
        let mut grads = (&actor_loss * n as f64)?.backward()?;
        let actor_grad = clip_grad_norm(&mut grads, &self.actor_vars, self.cfg.grad_clip)?;
        self.actor_opt.step(&grads)?;

        // 3. Eq. 9.
        soft_update(&self.actor_vm, &self.target_actor_vm, self.cfg.tau)?;
        soft_update(&self.critic_vm, &self.target_critic_vm, self.cfg.tau)?;
        Ok(Losses {
            critic: critic_loss.to_scalar::<f32>()? as f64,
            actor: actor_loss.to_scalar::<f32>()? as f64,
            q_mean,
            reward_abs: b.mean_abs_reward(),
            critic_grad,
            actor_grad,
        })
    }

    /// The critic's values `Q_i(o, a)` for a batch, `[N][B]` (tests and diagnostics).
    pub fn q_values(&self, b: &Batch) -> Result<Vec<Vec<f32>>> {
        let (n, od) = (self.team.chasers, obs_dim(self.team));
        let dev = &Device::Cpu;
        let obs = Tensor::from_slice(&b.obs, (b.size, n * od), dev)?;
        let act = Tensor::from_slice(&b.act, (b.size, n * ACT_DIM), dev)?;
        let q = self
            .critic
            .forward(&Tensor::cat(&[&obs, &act], 1)?.unsqueeze(0)?)?;
        Ok(q.squeeze(2)?.to_vec2()?)
    }

    /// Every parameter by checkpoint name (`actor.*`, `critic.*`, `target.actor.*`, ...).
    pub fn named_vars(&self) -> Vec<(String, Var)> {
        let mut out = Vec::new();
        let nets = [
            ("", &self.actor_vm),
            ("", &self.critic_vm),
            ("target.", &self.target_actor_vm),
            ("target.", &self.target_critic_vm),
        ];
        for (prefix, vm) in nets {
            out.extend(
                sorted_vars(vm)
                    .into_iter()
                    .map(|(n, v)| (format!("{prefix}{n}"), v)),
            );
        }
        out
    }
}
