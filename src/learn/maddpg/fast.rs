//! [`Maddpg::update`]'s round on the hand-written MLP passes of [`crate::learn::fastmlp`]
//! (`train.engine = fast`): the same equations, in the same order, on the same parameters.
//! Forward and backward passes run here; the gradients then go through the same clipping,
//! Adam and soft target updates as the candle path, so checkpoints and resumes do not care which
//! engine ran. Results agree with the candle path to float rounding (`tests/learners.rs`), not
//! bit for bit.

use candle_core::backprop::GradStore;
use candle_core::Var;
use candle_nn::VarMap;

use super::{actor_dims, critic_dims, Losses, Maddpg};
use crate::error::Result;
use crate::learn::adam::Adam;
use crate::learn::fastmlp::{backward, forward, store_grads, Grads, Layers, Scratch, View};
use crate::learn::nets::{clip_grad_norm, soft_update};
use crate::learn::replay::{Batch, ACT_DIM};

/// Chaser i's observation columns of a batch of joint observations of `n` chasers with `od`
/// floats each.
fn obs_of(data: &[f32], i: usize, n: usize, od: usize) -> View<'_> {
    View {
        data,
        offset: i * od,
        stride: n * od,
    }
}

/// Whole rows of a critic's input.
fn rows(data: &[f32], stride: usize) -> View<'_> {
    View {
        data,
        offset: 0,
        stride,
    }
}

/// Behaviour cloning's pull on row `r` of a chaser's pre-tanh actions `pre` (the demonstrations'
/// and DAgger's terms): adds the gradient of `weight / count * |tanh(pre_r) - want(k)|^2` to
/// `d_pre`, and each component's squared error to `sum`.
fn clone_row(
    pre: &[f32],
    d_pre: &mut [f32],
    r: usize,
    want: impl Fn(usize) -> f32,
    (weight, count): (f32, f32),
    sum: &mut f64,
) {
    for k in 0..ACT_DIM {
        let th = pre[r * ACT_DIM + k].tanh();
        let e = th - want(k);
        *sum += (e * e) as f64;
        d_pre[r * ACT_DIM + k] += weight * 2.0 * e * (1.0 - th * th) / count;
    }
}

/// The networks' gradients into candle's `GradStore`, then the same norm, clipping and Adam
/// step as the candle path; returns the norm before clipping.
fn apply(
    (vm, prefix, vars): (&VarMap, &str, &[Var]),
    grads: Vec<Grads>,
    dims: &[usize],
    clip: f64,
    opt: &mut Adam,
    s: &mut Scratch,
) -> Result<f64> {
    let mut store = GradStore::default();
    store_grads(&mut store, vm, prefix, dims, &grads)?;
    for g in grads {
        s.recycle_grads(g);
    }
    let norm = clip_grad_norm(&mut store, vars, clip)?;
    opt.step(&store)?;
    Ok(norm)
}

/// The shapes one update round works with: `n` chasers of `od` floats, batch `bs`, and the
/// critic's input of `ci` floats (`jo` observations, then the joint action).
#[derive(Clone, Copy)]
struct Shape {
    n: usize,
    od: usize,
    bs: usize,
    jo: usize,
    ja: usize,
    ci: usize,
}

impl Shape {
    /// Where chaser i's action component k sits in row r of a critic's input.
    fn slot(&self, r: usize, i: usize, k: usize) -> usize {
        r * self.ci + self.jo + i * ACT_DIM + k
    }
}

/// What the critic step hands the actor step and the round's report.
struct CriticStep {
    loss: f64,
    q_sum: f64,
    grad: f64,
}

/// The actor step's report: its loss and its gradient norm before clipping.
struct ActorStep {
    loss: f64,
    grad: f64,
}

impl Maddpg {
    /// One update round, as [`Maddpg::update`], on the hand-written passes: the critics (eq. 8),
    /// the actors through the updated critics (eq. 7, with the opt-in imitation terms), then
    /// eq. 9's soft updates.
    pub fn update_fast(&mut self, b: &Batch) -> Result<Losses> {
        self.actors_changed();
        let (n, od) = (self.team.chasers, crate::env::obs::obs_dim(self.team));
        let (jo, ja) = (n * od, n * ACT_DIM);
        let sh = Shape {
            n,
            od,
            bs: b.size,
            jo,
            ja,
            ci: jo + ja,
        };
        // Buffers from the last round; a round that fails part-way just starts a new set.
        let mut s = std::mem::take(&mut self.scratch);
        let mut cur_in = s.take_any(sh.bs * sh.ci);
        for r in 0..sh.bs {
            let (row, ci) = (r * sh.ci, sh.ci);
            cur_in[row..row + jo].copy_from_slice(&b.obs[r * jo..(r + 1) * jo]);
            cur_in[row + jo..row + ci].copy_from_slice(&b.act[r * ja..(r + 1) * ja]);
        }
        let critic = self.critic_step(b, sh, &cur_in, &mut s)?;
        let actor = self.actor_step(b, sh, &cur_in, &mut s)?;
        s.give(cur_in);
        self.scratch = s;
        // 3. Eq. 9.
        soft_update(&self.actor_vm, &self.target_actor_vm, self.cfg.tau)?;
        soft_update(&self.critic_vm, &self.target_critic_vm, self.cfg.tau)?;
        Ok(Losses {
            critic: critic.loss / n as f64,
            actor: actor.loss,
            q_mean: critic.q_sum / (n * sh.bs) as f64,
            reward_abs: b.mean_abs_reward(),
            critic_grad: critic.grad,
            actor_grad: actor.grad,
        })
    }

    /// Step 1, the critic (eq. 8), with the target actors' actions computed once for all
    /// critics; `cur_in` is the critics' input at the stored joint actions.
    fn critic_step(
        &mut self,
        b: &Batch,
        sh: Shape,
        cur_in: &[f32],
        s: &mut Scratch,
    ) -> Result<CriticStep> {
        let (n, od, bs, ci, jo) = (sh.n, sh.od, sh.bs, sh.ci, sh.jo);
        let (ad, cd) = (
            actor_dims(self.team, self.cfg.hidden),
            critic_dims(self.team, self.cfg.hidden),
        );
        let gamma = self.cfg.gamma as f32;
        let t_actor = Layers::read(&self.target_actor_vm, "actor", n, &ad)?;
        let t_critic = Layers::read(&self.target_critic_vm, "critic", n, &cd)?;
        let mut next_in = s.take_any(bs * ci); // written whole below
        for r in 0..bs {
            next_in[r * ci..r * ci + jo].copy_from_slice(&b.next_obs[r * jo..(r + 1) * jo]);
        }
        for i in 0..n {
            let t = forward(&t_actor, i, obs_of(&b.next_obs, i, n, od), bs, s);
            for (r, a) in t.output().chunks_exact(ACT_DIM).enumerate() {
                for (k, v) in a.iter().enumerate() {
                    next_in[sh.slot(r, i, k)] = v.tanh();
                }
            }
            s.recycle(t);
        }
        let critic = Layers::read(&self.critic_vm, "critic", n, &cd)?;
        let (mut loss, mut q_sum) = (0f64, 0f64);
        let mut grads = Vec::with_capacity(n);
        for i in 0..n {
            let q_next = forward(&t_critic, i, rows(&next_in, ci), bs, s);
            let mut ys = s.take_any(bs);
            for (r, y) in ys.iter_mut().enumerate() {
                // y = R + gamma (1 - terminated) Q'; truncation is not masked.
                *y = b.rew[r * n + i] + q_next.output()[r] * (1.0 - b.terminated[r]) * gamma;
            }
            s.recycle(q_next);
            let q = forward(&critic, i, rows(cur_in, ci), bs, s);
            let mut d_q = s.take_any(bs);
            let mut sq = 0f64;
            for (r, d) in d_q.iter_mut().enumerate() {
                let e = q.output()[r] - ys[r];
                sq += (e * e) as f64;
                q_sum += q.output()[r] as f64;
                // The loss is the sum over critics of each one's mean (N x the mean of all).
                *d = 2.0 * e / bs as f32;
            }
            loss += sq / bs as f64;
            let (g, _) = backward(&critic, rows(cur_in, ci), &q, &d_q, true, None, s);
            s.recycle(q);
            s.give(d_q);
            grads.push(g.expect("parameter gradients were asked for"));
            s.give(ys);
        }
        s.give(next_in);
        let net = (&self.critic_vm, "critic", &self.critic_vars[..]);
        let grad = apply(net, grads, &cd, self.cfg.grad_clip, &mut self.critic_opt, s)?;
        Ok(CriticStep { loss, q_sum, grad })
    }

    /// Step 2, the actor (eq. 7), through the updated critics: chaser i's action slots take
    /// mu_i(o_i).
    fn actor_step(
        &mut self,
        b: &Batch,
        sh: Shape,
        cur_in: &[f32],
        s: &mut Scratch,
    ) -> Result<ActorStep> {
        let (n, od, bs, ci) = (sh.n, sh.od, sh.bs, sh.ci);
        let (ad, cd) = (
            actor_dims(self.team, self.cfg.hidden),
            critic_dims(self.team, self.cfg.hidden),
        );
        let critic = Layers::read(&self.critic_vm, "critic", n, &cd)?;
        let actor = Layers::read(&self.actor_vm, "actor", n, &ad)?;
        let reg = self.cfg.actor_reg as f32;
        let mut imitation = Imitation::new(&self.cfg, b);
        let (mut q_mu_sum, mut pre_sq) = (0f64, 0f64);
        let mut joint = s.take_any(bs * ci);
        joint.copy_from_slice(cur_in);
        let mut grads = Vec::with_capacity(n);
        for i in 0..n {
            let a = forward(&actor, i, obs_of(&b.obs, i, n, od), bs, s);
            let pre = a.output();
            for r in 0..bs {
                for k in 0..ACT_DIM {
                    joint[sh.slot(r, i, k)] = pre[r * ACT_DIM + k].tanh();
                }
            }
            let q = forward(&critic, i, rows(&joint, ci), bs, s);
            q_mu_sum += q.output().iter().map(|&v| v as f64).sum::<f64>();
            let mut d_q = s.take_any(bs);
            d_q.fill(-1.0 / bs as f32);
            // dQ/da_i only: chaser i's two action columns of the critic's input.
            let own = sh.slot(0, i, 0)..sh.slot(0, i, ACT_DIM);
            let (_, d_in) = backward(&critic, rows(&joint, ci), &q, &d_q, false, Some(own), s);
            let d_in = d_in.expect("the input gradient was asked for");
            s.give(d_q);
            let mut d_pre = s.take_any(bs * ACT_DIM); // every entry set below
            for r in 0..bs {
                for k in 0..ACT_DIM {
                    let p = pre[r * ACT_DIM + k];
                    // tanh(p), put there above: not computed twice (tanh was 4 % of a round).
                    let th = joint[sh.slot(r, i, k)];
                    // Through tanh, plus the pre-tanh penalty reg * mean(pre^2) (times N).
                    d_pre[r * ACT_DIM + k] =
                        d_in[r * ACT_DIM + k] * (1.0 - th * th) + reg * p / bs as f32;
                    pre_sq += (p * p) as f64;
                    joint[sh.slot(r, i, k)] = cur_in[sh.slot(r, i, k)];
                }
            }
            // `joint` holds the stored actions again here.
            let pulled = (pre, &mut d_pre[..], q.output());
            imitation.pull(&critic, (b, sh, i), cur_in, &mut joint, pulled, s);
            s.recycle(q);
            let obs = obs_of(&b.obs, i, n, od);
            let (g, _) = backward(&actor, obs, &a, &d_pre, true, None, s);
            grads.push(g.expect("parameter gradients were asked for"));
            s.recycle(a);
            s.give(d_in);
            s.give(d_pre);
        }
        s.give(joint);
        let net = (&self.actor_vm, "actor", &self.actor_vars[..]);
        let grad = apply(net, grads, &ad, self.cfg.grad_clip, &mut self.actor_opt, s)?;
        let n_b = (n * bs) as f64;
        let (bc, dagger) = imitation.losses(n, bs, b.demo);
        let loss =
            -q_mu_sum / n_b + self.cfg.actor_reg * pre_sq / (n_b * ACT_DIM as f64) + bc + dagger;
        Ok(ActorStep { loss, grad })
    }
}

/// The opt-in imitation terms of the actor loss (a scripted teacher: not in the paper).
/// `train.demo_bc` clones the demonstrations (the last `b.demo` rows); `train.dagger` clones
/// every row's script label. Both are Q-filtered under `train.demo_q_filter`.
struct Imitation {
    /// `train.demo_bc` as the loss reports it (f64) and as the gradient uses it (f32).
    bc_weight: f64,
    bc: f32,
    dagger: f32,
    q_filter: bool,
    bc_sum: f64,
    dagger_sum: f64,
}

impl Imitation {
    fn new(cfg: &crate::config::TrainConfig, b: &Batch) -> Imitation {
        Imitation {
            bc_weight: cfg.demo_bc,
            bc: cfg.demo_bc as f32,
            // train.dagger: every row's label is the script's action for its state.
            dagger: if b.label.is_empty() {
                0.0
            } else {
                cfg.dagger as f32
            },
            q_filter: cfg.demo_q_filter,
            bc_sum: 0.0,
            dagger_sum: 0.0,
        }
    }

    /// Adds both terms' gradients for chaser i to `d_pre`, given the actor's pre-tanh actions
    /// `pre` and the critic's values `q_mu` at the actor's actions.
    fn pull(
        &mut self,
        critic: &Layers,
        (b, sh, i): (&Batch, Shape, usize),
        cur_in: &[f32],
        joint: &mut [f32],
        (pre, d_pre, q_mu): (&[f32], &mut [f32], &[f32]),
        s: &mut Scratch,
    ) {
        let (bs, ci) = (sh.bs, sh.ci);
        if self.bc > 0.0 && b.demo > 0 {
            // Nair et al. 2018: + demo_bc * |mu_i(o_i) - a_i|^2 (mean over the demonstration
            // rows) where Q_i(o, a) > Q_i(o, a_-i, mu_i(o_i)) (everywhere without the
            // train.demo_q_filter).
            let first = bs - b.demo;
            let at = View {
                data: cur_in,
                offset: first * ci,
                stride: ci,
            };
            let qd = forward(critic, i, at, b.demo, s);
            for (d, &q_a) in qd.output().iter().enumerate() {
                let r = first + d;
                if self.q_filter && q_a <= q_mu[r] {
                    continue;
                }
                let want = |k: usize| cur_in[sh.slot(r, i, k)];
                clone_row(
                    pre,
                    d_pre,
                    r,
                    want,
                    (self.bc, b.demo as f32),
                    &mut self.bc_sum,
                );
            }
            s.recycle(qd);
        }
        if self.dagger > 0.0 {
            // DAgger (Ross et al. 2011): + dagger * |mu_i(o_i) - label_i|^2 (mean over the
            // rows), Q-filtered with train.demo_q_filter: where Q_i(o, a_-i, label_i) >
            // Q_i(o, a_-i, mu_i(o_i)).
            let label = |r: usize, k: usize| b.label[r * sh.ja + i * ACT_DIM + k];
            let q_label = self.q_filter.then(|| {
                for r in 0..bs {
                    for k in 0..ACT_DIM {
                        joint[sh.slot(r, i, k)] = label(r, k);
                    }
                }
                let q_l = forward(critic, i, rows(joint, ci), bs, s);
                for r in 0..bs {
                    for k in 0..ACT_DIM {
                        joint[sh.slot(r, i, k)] = cur_in[sh.slot(r, i, k)];
                    }
                }
                q_l
            });
            for (r, &q_r) in q_mu.iter().enumerate().take(bs) {
                if let Some(ql) = &q_label {
                    if ql.output()[r] <= q_r {
                        continue;
                    }
                }
                let want = |k: usize| label(r, k);
                clone_row(
                    pre,
                    d_pre,
                    r,
                    want,
                    (self.dagger, bs as f32),
                    &mut self.dagger_sum,
                );
            }
            if let Some(ql) = q_label {
                s.recycle(ql);
            }
        }
    }

    /// The two terms' shares of the reported actor loss.
    fn losses(&self, n: usize, bs: usize, demo: usize) -> (f64, f64) {
        (
            self.bc_weight * self.bc_sum / (n * demo.max(1)) as f64,
            self.dagger as f64 * self.dagger_sum / (n * bs) as f64,
        )
    }
}
