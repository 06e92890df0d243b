//! [`Icm`]'s bonus and update on the hand-written passes of [`crate::learn::fastmlp`] (the fast
//! engine with `train.icm.fast`): the same equations on the same parameters, the gradients then
//! through the same clipping and Adam step as the candle path. Agrees with it to float
//! rounding (tests/icm.rs).

use candle_core::backprop::GradStore;

use super::Icm;
use crate::error::Result;
use crate::learn::fastmlp::{backward, forward, store_grads, Grads, Layers, Scratch, View};
use crate::learn::nets::clip_grad_norm;
use crate::learn::replay::{Batch, ACT_DIM};

/// Row-major `rows x (a + b)` from the rows of two `rows x a` and `rows x b` views.
fn concat(x: View, a: usize, y: View, b: usize, rows: usize) -> Vec<f32> {
    let mut out = Vec::with_capacity(rows * (a + b));
    for r in 0..rows {
        let (i, j) = (x.offset + r * x.stride, y.offset + r * y.stride);
        out.extend_from_slice(&x.data[i..i + a]);
        out.extend_from_slice(&y.data[j..j + b]);
    }
    out
}

fn whole(data: &[f32], stride: usize) -> View<'_> {
    View {
        data,
        offset: 0,
        stride,
    }
}

/// `acc += g`, layer by layer.
fn add_grads(acc: &mut Grads, g: &Grads) {
    for (a, b) in acc.w.iter_mut().zip(&g.w).chain(acc.b.iter_mut().zip(&g.b)) {
        for (x, y) in a.iter_mut().zip(b) {
            *x += y;
        }
    }
}

impl Icm {
    fn layers(&self, which: usize) -> Result<Layers> {
        let (name, dims) = &self.dims[which];
        Layers::read(&self.vm, name, self.team.chasers, dims)
    }

    /// [`Icm::bonus`] on the one-row passes, over a copy of the parameters read once after each
    /// change: `eta * 0.5 |f(phi(o), a) - phi(o')|^2` per chaser.
    pub fn bonus_fast(&self, obs: &[f32], act: &[f32], next: &[f32]) -> Result<Vec<f32>> {
        let (nc, od) = (self.team.chasers, crate::env::obs::obs_dim(self.team));
        let f = self.cfg.feature;
        let mut cache = self.cache.borrow_mut();
        if cache.is_none() {
            *cache = Some([self.layers(0)?, self.layers(2)?]);
        }
        let [encoder, model] = cache.as_ref().expect("filled above");
        let mut s = self.scratch.borrow_mut();
        let mut out = Vec::with_capacity(nc);
        let mut joint = vec![0f32; f + ACT_DIM];
        for i in 0..nc {
            let at = |data| View {
                data,
                offset: i * od,
                stride: od,
            };
            let phi = forward(encoder, i, at(obs), 1, &mut s);
            let phi_next = forward(encoder, i, at(next), 1, &mut s);
            joint[..f].copy_from_slice(phi.output());
            joint[f..].copy_from_slice(&act[i * ACT_DIM..(i + 1) * ACT_DIM]);
            let pred = forward(model, i, whole(&joint, f + ACT_DIM), 1, &mut s);
            let sq: f32 = pred
                .output()
                .iter()
                .zip(phi_next.output())
                .map(|(p, q)| (p - q) * (p - q))
                .sum();
            out.push(sq * 0.5 * self.cfg.eta as f32);
            for t in [phi, phi_next, pred] {
                s.recycle(t);
            }
        }
        Ok(out)
    }

    /// [`Icm::update`] on the hand-written passes. Per chaser, with `e = f(phi(o), a) - phi(o')`
    /// and `a^ = tanh(z)` of the inverse model on `[phi(o), phi(o')]`, the gradient of
    /// `N ((1 - beta) L_inv + beta L_fwd)` (each module's own terms) is
    /// `dz = (1 - beta) / B (a^ - a)(1 - a^2)` and `d f = beta / B e = -d phi(o')`, back through
    /// the inverse and forward models into both encodings, then through the encoder twice.
    pub fn update_fast(&mut self, b: &Batch, grad_clip: f64) -> Result<f64> {
        self.params_changed();
        let (nc, od) = (self.team.chasers, crate::env::obs::obs_dim(self.team));
        let (bs, f) = (b.size, self.cfg.feature);
        let beta = self.cfg.beta as f32;
        let (encoder, inverse, model) = (self.layers(0)?, self.layers(1)?, self.layers(2)?);
        let mut s = Scratch::default();
        let mut grads: [Vec<Grads>; 3] = Default::default();
        let (mut l_inv, mut l_fwd) = (0f64, 0f64);
        for i in 0..nc {
            let per = |data, d| View {
                data,
                offset: i * d,
                stride: nc * d,
            };
            let (o, a, n) = (per(&b.obs, od), per(&b.act, ACT_DIM), per(&b.next_obs, od));
            let phi = forward(&encoder, i, o, bs, &mut s);
            let phi_next = forward(&encoder, i, n, bs, &mut s);
            let fwd_in = concat(whole(phi.output(), f), f, a, ACT_DIM, bs);
            let pred = forward(&model, i, whole(&fwd_in, f + ACT_DIM), bs, &mut s);
            let inv_in = concat(
                whole(phi.output(), f),
                f,
                whole(phi_next.output(), f),
                f,
                bs,
            );
            let z = forward(&inverse, i, whole(&inv_in, 2 * f), bs, &mut s);

            // Forward loss: mean over rows of 0.5 |e|^2.
            let mut d_pred = vec![0f32; bs * f];
            for ((d, p), q) in d_pred.iter_mut().zip(pred.output()).zip(phi_next.output()) {
                let e = p - q;
                l_fwd += 0.5 * (e * e) as f64;
                *d = beta / bs as f32 * e;
            }
            // Inverse loss: mean over rows and action components of (tanh z - a)^2.
            let mut d_z = vec![0f32; bs * ACT_DIM];
            for r in 0..bs {
                for k in 0..ACT_DIM {
                    let y = z.output()[r * ACT_DIM + k].tanh();
                    let diff = y - a.data[a.offset + r * a.stride + k];
                    l_inv += (diff * diff) as f64;
                    d_z[r * ACT_DIM + k] = (1.0 - beta) / bs as f32 * diff * (1.0 - y * y);
                }
            }
            let (g_inv, d_inv_in) = backward(
                &inverse,
                whole(&inv_in, 2 * f),
                &z,
                &d_z,
                true,
                Some(0..2 * f),
                &mut s,
            );
            let (g_fwd, d_fwd_in) = backward(
                &model,
                whole(&fwd_in, f + ACT_DIM),
                &pred,
                &d_pred,
                true,
                Some(0..f + ACT_DIM),
                &mut s,
            );
            let (d_inv_in, d_fwd_in) = (d_inv_in.expect("asked"), d_fwd_in.expect("asked"));
            let mut d_phi = vec![0f32; bs * f];
            let mut d_next = vec![0f32; bs * f];
            for r in 0..bs {
                for c in 0..f {
                    d_phi[r * f + c] = d_inv_in[r * 2 * f + c] + d_fwd_in[r * (f + ACT_DIM) + c];
                    d_next[r * f + c] = d_inv_in[r * 2 * f + f + c] - d_pred[r * f + c];
                }
            }
            let (g_enc, _) = backward(&encoder, o, &phi, &d_phi, true, None, &mut s);
            let (g_enc_next, _) = backward(&encoder, n, &phi_next, &d_next, true, None, &mut s);
            let mut g_enc = g_enc.expect("asked");
            add_grads(&mut g_enc, &g_enc_next.expect("asked"));
            grads[0].push(g_enc);
            grads[1].push(g_inv.expect("asked"));
            grads[2].push(g_fwd.expect("asked"));
            for t in [phi, phi_next, pred, z] {
                s.recycle(t);
            }
        }
        let mut store = GradStore::default();
        for (k, g) in grads.iter().enumerate() {
            let (name, dims) = &self.dims[k];
            store_grads(&mut store, &self.vm, name, dims, g)?;
        }
        clip_grad_norm(&mut store, &self.vars, grad_clip)?;
        self.opt.step(&store)?;
        let rows = (nc * bs) as f64;
        let beta = self.cfg.beta;
        Ok((1.0 - beta) * l_inv / (rows * ACT_DIM as f64) + beta * l_fwd / rows)
    }
}
