//! [`Maddpg::update`]'s round on the hand-written MLP passes of [`crate::fastmlp`]
//! (`train.engine = fast`): the same equations, in the same order, on the same parameters.
//! Forward and backward passes run here; the gradients then go through the same clipping,
//! Adam and soft target updates as the candle path, so checkpoints and resumes do not care which
//! engine ran. Results agree with the candle path to float rounding (`tests/learners.rs`), not
//! bit for bit.

use candle_core::backprop::GradStore;
use candle_core::Var;
use candle_nn::VarMap;

use super::{actor_dims, critic_dims, grad_norm, Losses, Maddpg};
use crate::adam::Adam;
use crate::error::Result;
use crate::fastmlp::{backward, forward, store_grads, Grads, Layers, Scratch, View};
use crate::nets::{clip_grad_norm, soft_update};
use crate::replay::{Batch, ACT_DIM};
use crate::rng::Rng;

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

/// One network kind's gradients: its variables and the per-chaser gradients of each of its
/// networks (one, or two for the twin critics).
struct Net<'a> {
    vm: &'a VarMap,
    prefix: &'static str,
    vars: &'a [Var],
    grads: Vec<Grads>,
}

/// The networks' gradients into candle's `GradStore`, then the same norm, clipping (per
/// network) and Adam step as the candle path; returns the first network's norm before clipping.
fn apply(
    nets: Vec<Net>,
    dims: &[usize],
    clip: f64,
    opt: &mut Adam,
    s: &mut Scratch,
) -> Result<f64> {
    let mut store = GradStore::default();
    let mut first_norm = None;
    for net in nets {
        store_grads(&mut store, net.vm, net.prefix, dims, &net.grads)?;
        for g in net.grads {
            s.recycle_grads(g);
        }
        let norm = grad_norm(&store, net.vars)?;
        first_norm.get_or_insert(norm);
        clip_grad_norm(&mut store, net.vars, clip)?;
    }
    opt.step(&store)?;
    Ok(first_norm.unwrap_or(0.0))
}

impl Maddpg {
    /// One update round, as [`Maddpg::update`], on the hand-written passes; with the TD3
    /// options of [`crate::config::TrainConfig`] (twin critics, target smoothing drawn from
    /// `rng`, delayed actor and target steps) where they are on.
    pub fn update_fast(&mut self, b: &Batch, rng: &mut Rng) -> Result<Losses> {
        self.actors_changed();
        let (n, od) = (self.team.chasers, crate::obs::obs_dim(self.team));
        let bs = b.size;
        let (jo, ja) = (n * od, n * ACT_DIM);
        let ci = jo + ja; // a critic's input: every observation, then every action
        let (ad, cd) = (
            actor_dims(self.team, self.cfg.hidden),
            critic_dims(self.team, self.cfg.hidden),
        );
        let gamma = self.cfg.gamma as f32;
        // Buffers from the last round; a round that fails part-way just starts a new set.
        let mut s = std::mem::take(&mut self.scratch);

        // 1. Critic, eq. 8, with the target actors' actions computed once for all critics.
        let t_actor = Layers::read(&self.target_actor_vm, "actor", n, &ad)?;
        let t_critic = Layers::read(&self.target_critic_vm, "critic", n, &cd)?;
        let mut next_in = s.take_any(bs * ci); // written whole below
        let mut cur_in = s.take_any(bs * ci);
        for r in 0..bs {
            next_in[r * ci..r * ci + jo].copy_from_slice(&b.next_obs[r * jo..(r + 1) * jo]);
            cur_in[r * ci..r * ci + jo].copy_from_slice(&b.obs[r * jo..(r + 1) * jo]);
            cur_in[r * ci + jo..(r + 1) * ci].copy_from_slice(&b.act[r * ja..(r + 1) * ja]);
        }
        let (sigma, clip) = (self.cfg.target_noise, self.cfg.target_noise_clip);
        for i in 0..n {
            let t = forward(&t_actor, i, obs_of(&b.next_obs, i, n, od), bs, &mut s);
            for (r, a) in t.output().chunks_exact(ACT_DIM).enumerate() {
                for (k, v) in a.iter().enumerate() {
                    let mut a = v.tanh();
                    if sigma > 0.0 {
                        // TD3's smoothing: a' = clip(mu'(o') + clip(sigma N(0, 1), -c, c), -1, 1).
                        let eps = (sigma * rng.normal()).clamp(-clip, clip) as f32;
                        a = (a + eps).clamp(-1.0, 1.0);
                    }
                    next_in[r * ci + jo + i * ACT_DIM + k] = a;
                }
            }
            s.recycle(t);
        }
        let critic = Layers::read(&self.critic_vm, "critic", n, &cd)?;
        let twin = match (&self.critic2_vm, &self.target_critic2_vm) {
            (Some(c2), Some(t2)) => Some((
                Layers::read(c2, "critic2", n, &cd)?,
                Layers::read(t2, "critic2", n, &cd)?,
            )),
            _ => None,
        };
        let (mut critic_loss, mut q_sum) = (0f64, 0f64);
        let mut grads = Vec::with_capacity(n);
        let mut grads2 = Vec::with_capacity(n);
        for i in 0..n {
            let q_next = forward(&t_critic, i, rows(&next_in, ci), bs, &mut s);
            // Clipped double Q: with twin critics the bootstrap takes min(Q'_1, Q'_2).
            let q2_next = twin
                .as_ref()
                .map(|(_, t2)| forward(t2, i, rows(&next_in, ci), bs, &mut s));
            let mut ys = s.take_any(bs);
            for (r, y) in ys.iter_mut().enumerate() {
                let mut qn = q_next.output()[r];
                if let Some(q2) = &q2_next {
                    qn = qn.min(q2.output()[r]);
                }
                // y = R + gamma (1 - terminated) Q'; truncation is not masked.
                *y = b.rew[r * n + i] + qn * (1.0 - b.terminated[r]) * gamma;
            }
            s.recycle(q_next);
            if let Some(q2) = q2_next {
                s.recycle(q2);
            }
            let fit = |net: &Layers, q_sum: &mut f64, s: &mut Scratch| {
                let q = forward(net, i, rows(&cur_in, ci), bs, s);
                let mut d_q = s.take_any(bs);
                let mut loss = 0f64;
                for (r, d) in d_q.iter_mut().enumerate() {
                    let e = q.output()[r] - ys[r];
                    loss += (e * e) as f64;
                    *q_sum += q.output()[r] as f64;
                    // The loss is the sum over critics of each one's mean (N x the mean of all).
                    *d = 2.0 * e / bs as f32;
                }
                let (g, _) = backward(net, rows(&cur_in, ci), &q, &d_q, true, false, s);
                s.recycle(q);
                s.give(d_q);
                (
                    loss / bs as f64,
                    g.expect("parameter gradients were asked for"),
                )
            };
            let (loss, g) = fit(&critic, &mut q_sum, &mut s);
            critic_loss += loss;
            grads.push(g);
            if let Some((c2, _)) = &twin {
                let mut unused = 0f64; // q_mean and the loss report the first critic
                grads2.push(fit(c2, &mut unused, &mut s).1);
            }
            s.give(ys);
        }
        s.give(next_in);
        let mut nets = vec![Net {
            vm: &self.critic_vm,
            prefix: "critic",
            vars: &self.critic_vars,
            grads,
        }];
        if let Some(vm) = &self.critic2_vm {
            nets.push(Net {
                vm,
                prefix: "critic2",
                vars: &self.critic2_vars,
                grads: grads2,
            });
        }
        let critic_grad = apply(nets, &cd, self.cfg.grad_clip, &mut self.critic_opt, &mut s)?;
        let n_b = (n * bs) as f64;
        let losses = |(actor, actor_grad): (f64, f64)| Losses {
            critic: critic_loss / n as f64,
            actor,
            q_mean: q_sum / n_b,
            reward_abs: b.mean_abs_reward(),
            critic_grad,
            actor_grad,
        };
        if self.critic_opt.steps() % self.cfg.policy_delay != 0 {
            // TD3's delay: no actor or target step this round.
            s.give(cur_in);
            self.scratch = s;
            return Ok(losses(self.last_actor));
        }

        // 2. Actor, eq. 7, through the updated critics: chaser i's action slots take mu_i(o_i).
        let critic = Layers::read(&self.critic_vm, "critic", n, &cd)?;
        let actor = Layers::read(&self.actor_vm, "actor", n, &ad)?;
        let reg = self.cfg.actor_reg as f32;
        let bc = self.cfg.demo_bc as f32;
        let mut bc_sum = 0f64;
        // train.dagger: every row's label is the script's action for its state.
        let dg = match b.label.is_empty() {
            true => 0.0,
            false => self.cfg.dagger as f32,
        };
        let mut dagger_sum = 0f64;
        let (mut q_mu_sum, mut pre_sq) = (0f64, 0f64);
        let mut joint = s.take_any(bs * ci);
        joint.copy_from_slice(&cur_in);
        let mut grads = Vec::with_capacity(n);
        let slot = |r: usize, i: usize, k: usize| r * ci + jo + i * ACT_DIM + k;
        for i in 0..n {
            let a = forward(&actor, i, obs_of(&b.obs, i, n, od), bs, &mut s);
            let pre = a.output();
            for r in 0..bs {
                for k in 0..ACT_DIM {
                    joint[slot(r, i, k)] = pre[r * ACT_DIM + k].tanh();
                }
            }
            let q = forward(&critic, i, rows(&joint, ci), bs, &mut s);
            q_mu_sum += q.output().iter().map(|&v| v as f64).sum::<f64>();
            // train.demo_bc: the critic's value of the demonstrated joint actions, for the
            // Q-filter below (the last b.demo rows).
            let q_demo = (bc > 0.0 && b.demo > 0).then(|| {
                let at = View {
                    data: &cur_in,
                    offset: (bs - b.demo) * ci,
                    stride: ci,
                };
                forward(&critic, i, at, b.demo, &mut s)
            });
            let mut d_q = s.take_any(bs);
            d_q.fill(-1.0 / bs as f32);
            let (_, d_in) = backward(&critic, rows(&joint, ci), &q, &d_q, false, true, &mut s);
            let d_in = d_in.expect("the input gradient was asked for");
            s.give(d_q);
            let mut d_pre = s.take_any(bs * ACT_DIM); // every entry set below
            for r in 0..bs {
                for k in 0..ACT_DIM {
                    let p = pre[r * ACT_DIM + k];
                    let th = p.tanh();
                    // Through tanh, plus the pre-tanh penalty reg * mean(pre^2) (times N).
                    d_pre[r * ACT_DIM + k] =
                        d_in[slot(r, i, k)] * (1.0 - th * th) + reg * p / bs as f32;
                    pre_sq += (p * p) as f64;
                    joint[slot(r, i, k)] = cur_in[slot(r, i, k)];
                }
            }
            if let Some(qd) = q_demo {
                // Nair et al. 2018: + demo_bc * |mu_i(o_i) - a_i|^2 (mean over the demonstration
                // rows) where Q_i(o, a) > Q_i(o, a_-i, mu_i(o_i)) (everywhere without the
                // train.demo_q_filter).
                let first = bs - b.demo;
                for (d, &q_a) in qd.output().iter().enumerate() {
                    let r = first + d;
                    if self.cfg.demo_q_filter && q_a <= q.output()[r] {
                        continue;
                    }
                    let want = |k: usize| cur_in[slot(r, i, k)];
                    clone_row(pre, &mut d_pre, r, want, (bc, b.demo as f32), &mut bc_sum);
                }
                s.recycle(qd);
            }
            if dg > 0.0 {
                // DAgger (Ross et al. 2011): + dagger * |mu_i(o_i) - label_i|^2 (mean over the
                // rows), Q-filtered with train.demo_q_filter: where Q_i(o, a_-i, label_i) >
                // Q_i(o, a_-i, mu_i(o_i)). `joint` holds the stored actions again here.
                let label = |r: usize, k: usize| b.label[r * ja + i * ACT_DIM + k];
                let q_label = self.cfg.demo_q_filter.then(|| {
                    for r in 0..bs {
                        for k in 0..ACT_DIM {
                            joint[slot(r, i, k)] = label(r, k);
                        }
                    }
                    let q_l = forward(&critic, i, rows(&joint, ci), bs, &mut s);
                    for r in 0..bs {
                        for k in 0..ACT_DIM {
                            joint[slot(r, i, k)] = cur_in[slot(r, i, k)];
                        }
                    }
                    q_l
                });
                for r in 0..bs {
                    if let Some(ql) = &q_label {
                        if ql.output()[r] <= q.output()[r] {
                            continue;
                        }
                    }
                    let want = |k: usize| label(r, k);
                    clone_row(pre, &mut d_pre, r, want, (dg, bs as f32), &mut dagger_sum);
                }
                if let Some(ql) = q_label {
                    s.recycle(ql);
                }
            }
            s.recycle(q);
            let (g, _) = backward(
                &actor,
                obs_of(&b.obs, i, n, od),
                &a,
                &d_pre,
                true,
                false,
                &mut s,
            );
            grads.push(g.expect("parameter gradients were asked for"));
            s.recycle(a);
            s.give(d_in);
            s.give(d_pre);
        }
        s.give(joint);
        s.give(cur_in);
        let nets = vec![Net {
            vm: &self.actor_vm,
            prefix: "actor",
            vars: &self.actor_vars,
            grads,
        }];
        let actor_grad = apply(nets, &ad, self.cfg.grad_clip, &mut self.actor_opt, &mut s)?;
        self.scratch = s;

        // 3. Eq. 9.
        soft_update(&self.actor_vm, &self.target_actor_vm, self.cfg.tau)?;
        soft_update(&self.critic_vm, &self.target_critic_vm, self.cfg.tau)?;
        if let (Some(c2), Some(t2)) = (&self.critic2_vm, &self.target_critic2_vm) {
            soft_update(c2, t2, self.cfg.tau)?;
        }
        let actor = -q_mu_sum / n_b
            + self.cfg.actor_reg * pre_sq / (n_b * ACT_DIM as f64)
            + self.cfg.demo_bc * bc_sum / (n * b.demo.max(1)) as f64
            + dg as f64 * dagger_sum / n_b;
        self.last_actor = (actor, actor_grad);
        Ok(losses(self.last_actor))
    }
}
