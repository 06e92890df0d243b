//! Pathak et al.'s intrinsic curiosity module (2017), one per chaser on its own observation.
//!
//! Encoder `phi`: obs -> 64 -> 32; inverse model `[phi(o), phi(o')] -> 64 -> action` (tanh, MSE:
//! actions are continuous); forward model `[phi(o), a] -> 64 -> 32`. Loss
//! `(1 - beta) L_inv + beta L_fwd`, beta = 0.2. Bonus `eta * 0.5 |f(phi(o), a) - phi(o')|^2`,
//! computed when the transition is collected and logged apart from the extrinsic reward.
//!
//! The bonus is computed at every environment step, where candle's cost per operation, not the
//! arithmetic, sets the pace. With the fast engine (`train.engine = fast`) it runs on
//! [`crate::learn::fastmlp`]'s one-row passes over a copy of the parameters read once after each
//! change (tests/icm.rs checks that both agree); so does the update, whose candle graph at batch
//! 1024 made MADDPG-ICM runs 3-4x longer than MADDPG's.

use candle_core::{Device, Tensor, Var, D};
use candle_nn::{VarBuilder, VarMap};

use crate::learn::adam::Adam;

use crate::config::IcmConfig;
use crate::env::obs::obs_dim;
use crate::env::world::Team;
use crate::error::Result;
use crate::learn::fastmlp::Layers;
use crate::learn::nets::{clip_grad_norm, init_mlp, sorted_vars, BatchedMlp};
use crate::learn::replay::{Batch, ACT_DIM};
use crate::rng::Rng;

mod fast;

/// The curiosity modules of all chasers.
pub struct Icm {
    cfg: IcmConfig,
    /// How many chasers have a module (one each) and what they observe.
    team: Team,
    pub vm: VarMap,
    encoder: BatchedMlp,
    inverse: BatchedMlp,
    forward: BatchedMlp,
    vars: Vec<Var>,
    pub opt: Adam,
    /// The three networks' names and layer sizes: encoder, inverse model, forward model.
    dims: [(&'static str, Vec<usize>); 3],
    /// The bonus and the update on the hand-written passes ([`fast`]).
    fast: bool,
    /// The encoder's and the forward model's parameters for the fast bonus; `None` after a change.
    cache: std::cell::RefCell<Option<[Layers; 2]>>,
    /// The fast bonus's buffers, kept between calls (it runs at every environment step).
    scratch: std::cell::RefCell<crate::learn::fastmlp::Scratch>,
}

impl Icm {
    /// Fresh modules for `team`'s chasers drawn from `rng`; `fast`: the bonus and the update
    /// on the hand-written passes.
    pub fn new(cfg: &IcmConfig, team: Team, fast: bool, rng: &mut Rng) -> Result<Icm> {
        let (h, f) = (cfg.hidden, cfg.feature);
        let (nc, od) = (team.chasers, obs_dim(team));
        let dims = [
            ("icm.encoder", vec![od, h, f]),
            ("icm.inverse", vec![2 * f, h, ACT_DIM]),
            ("icm.forward", vec![f + ACT_DIM, h, f]),
        ];
        let vm = VarMap::new();
        for (p, d) in &dims {
            init_mlp(&vm, p, nc, d, rng)?;
        }
        let vb = VarBuilder::from_varmap(&vm, candle_core::DType::F32, &Device::Cpu);
        let net = |k: usize| BatchedMlp::new(vb.pp(dims[k].0), nc, &dims[k].1);
        let vars: Vec<Var> = sorted_vars(&vm).into_iter().map(|(_, v)| v).collect();
        Ok(Icm {
            cfg: *cfg,
            team,
            encoder: net(0)?,
            inverse: net(1)?,
            forward: net(2)?,
            opt: Adam::new(vars.clone(), cfg.lr)?,
            vars,
            vm,
            dims,
            fast,
            cache: Default::default(),
            scratch: Default::default(),
        })
    }

    /// Drops the fast bonus's copy of the parameters (after loading or restoring them).
    pub fn params_changed(&self) {
        *self.cache.borrow_mut() = None;
    }

    /// `eta * 0.5 |f(phi(o), a) - phi(o')|^2` per chaser, for `[N, B, *]` inputs: `[N, B]`.
    fn surprise(
        &self,
        obs: &Tensor,
        act: &Tensor,
        next: &Tensor,
    ) -> Result<(Tensor, Tensor, Tensor)> {
        let phi = self.encoder.forward(obs)?;
        let phi_next = self.encoder.forward(next)?;
        let pred = self
            .forward
            .forward(&Tensor::cat(&[&phi, act], D::Minus1)?)?;
        let err = (pred - &phi_next)?
            .sqr()?
            .sum(D::Minus1)?
            .affine(0.5, 0.0)?;
        Ok((err, phi, phi_next))
    }

    /// The bonus of one joint step (`obs`, `next`: `N * OBS`; `act`: `N * 2`), per chaser.
    pub fn bonus(&self, obs: &[f32], act: &[f32], next: &[f32]) -> Result<Vec<f32>> {
        if self.fast {
            return self.bonus_fast(obs, act, next);
        }
        self.bonus_candle(obs, act, next)
    }

    /// [`Icm::bonus`] on candle.
    pub fn bonus_candle(&self, obs: &[f32], act: &[f32], next: &[f32]) -> Result<Vec<f32>> {
        let (nc, od) = (self.team.chasers, obs_dim(self.team));
        let dev = &Device::Cpu;
        let o = Tensor::from_slice(obs, (nc, 1, od), dev)?;
        let a = Tensor::from_slice(act, (nc, 1, ACT_DIM), dev)?;
        let n = Tensor::from_slice(next, (nc, 1, od), dev)?;
        let (err, _, _) = self.surprise(&o, &a, &n)?;
        Ok((err * self.cfg.eta)?.flatten_all()?.to_vec1()?)
    }

    /// One gradient step on a batch; returns the mean per-chaser loss.
    pub fn update(&mut self, b: &Batch, grad_clip: f64) -> Result<f64> {
        if self.fast {
            return self.update_fast(b, grad_clip);
        }
        self.update_candle(b, grad_clip)
    }

    /// [`Icm::update`] on candle.
    pub fn update_candle(&mut self, b: &Batch, grad_clip: f64) -> Result<f64> {
        let (nc, od) = (self.team.chasers, obs_dim(self.team));
        self.params_changed();
        let dev = &Device::Cpu;
        let bs = b.size;
        let split = |x: &[f32], d: usize| -> Result<Tensor> {
            Ok(Tensor::from_slice(x, (bs, nc, d), dev)?
                .transpose(0, 1)?
                .contiguous()?)
        };
        let (o, a, n) = (
            split(&b.obs, od)?,
            split(&b.act, ACT_DIM)?,
            split(&b.next_obs, od)?,
        );
        let (err, phi, phi_next) = self.surprise(&o, &a, &n)?;
        let l_fwd = err.mean_all()?;
        let a_hat = self
            .inverse
            .forward(&Tensor::cat(&[&phi, &phi_next], D::Minus1)?)?
            .tanh()?;
        let l_inv = (a_hat - &a)?.sqr()?.mean_all()?;
        let beta = self.cfg.beta;
        let loss = ((l_inv * (1.0 - beta))? + (l_fwd * beta)?)?;
        let mut grads = (&loss * nc as f64)?.backward()?;
        clip_grad_norm(&mut grads, &self.vars, grad_clip)?;
        self.opt.step(&grads)?;
        Ok(loss.to_scalar::<f32>()? as f64)
    }

    /// Every parameter by checkpoint name (`icm.*`).
    pub fn named_vars(&self) -> Vec<(String, Var)> {
        sorted_vars(&self.vm)
    }
}
