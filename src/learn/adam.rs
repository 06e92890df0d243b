//! Adam (Kingma and Ba 2015) whose moments can be saved and restored, so that a resumed run
//! continues exactly where it stopped.
//!
//! candle's `AdamW` keeps its moments private, so a checkpoint could not hold them. This is the
//! same arithmetic as candle-nn 0.11's `AdamW::step` with `weight_decay: 0` (plain Adam, as in
//! openai/maddpg), operation for operation, so runs are bit-identical to the ones made with it
//! (`tests/learners.rs` checks twenty steps against candle's, bit for bit):
//!
//! `m = beta1 m + (1 - beta1) g`, `v = beta2 v + (1 - beta2) g^2`,
//! `theta -= lr (m / (1 - beta1^t)) / (sqrt(v / (1 - beta2^t)) + eps)`.
//!
//! candle computes that as eleven tensor operations a parameter, each a pass over it and a new
//! buffer; here it is one loop over plain f32 moments, with each of candle's roundings in its
//! order: a tensor times a float is candle's `affine`, `x * (c as f32) + 0.0` (the `+ 0.0`
//! turns -0 into +0, so it stays), and a tensor plus a float `x * 1.0 + (c as f32)`.
//!
//! ```
//! use candle_core::{Device, Tensor, Var};
//! use maddpg_e::adam::Adam;
//! let w = Var::new(&[1.0f32, -2.0], &Device::Cpu).unwrap();
//! let mut opt = Adam::new(vec![w.clone()], 0.1).unwrap();
//! let loss = w.as_tensor().sqr().unwrap().sum_all().unwrap();
//! opt.step(&loss.backward().unwrap()).unwrap();
//! // The first Adam step moves every weight by lr against the sign of its gradient.
//! let after: Vec<f32> = w.as_tensor().to_vec1().unwrap();
//! assert!((after[0] - 0.9).abs() < 1e-6 && (after[1] + 1.9).abs() < 1e-6);
//! assert_eq!(opt.steps(), 1);
//! ```

use candle_core::backprop::GradStore;
use candle_core::{Tensor, Var};

use crate::error::{Error, Result};
use crate::learn::nets::flat_f32;

/// candle-nn's `ParamsAdamW` defaults (PyTorch's): beta1 0.9, beta2 0.999, eps 1e-8.
const BETA1: f64 = 0.9;
const BETA2: f64 = 0.999;
const EPS: f64 = 1e-8;

/// One parameter and its two moments (flat, in the parameter's row-major order).
struct Slot {
    var: Var,
    m: Vec<f32>,
    v: Vec<f32>,
}

/// Adam over a fixed list of variables.
pub struct Adam {
    slots: Vec<Slot>,
    step_t: usize,
    lr: f64,
}

impl Adam {
    /// An optimizer for `vars` with learning rate `lr` and zero moments.
    pub fn new(vars: Vec<Var>, lr: f64) -> Result<Adam> {
        let slots = vars
            .into_iter()
            .map(|var| {
                if var.dtype() != candle_core::DType::F32 {
                    return Err(Error::Checkpoint(format!(
                        "Adam works on f32 parameters, not {:?}",
                        var.dtype()
                    )));
                }
                let len = var.elem_count();
                Ok(Slot {
                    m: vec![0.0; len],
                    v: vec![0.0; len],
                    var,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Adam {
            slots,
            step_t: 0,
            lr,
        })
    }

    /// The learning rate.
    pub fn learning_rate(&self) -> f64 {
        self.lr
    }

    /// Changes the learning rate from the next step on.
    pub fn set_learning_rate(&mut self, lr: f64) {
        self.lr = lr;
    }

    /// Steps taken (Adam's t, which sets the bias corrections).
    pub fn steps(&self) -> usize {
        self.step_t
    }

    /// One step along the gradients in `grads`; variables without a gradient stay put.
    pub fn step(&mut self, grads: &GradStore) -> Result<()> {
        self.step_t += 1;
        let scale_m = 1f64 / (1f64 - BETA1.powi(self.step_t as i32));
        let scale_v = 1f64 / (1f64 - BETA2.powi(self.step_t as i32));
        // candle's scalars, as its `affine` casts them.
        let (b1, c1) = (BETA1 as f32, (1.0 - BETA1) as f32);
        let (b2, c2) = (BETA2 as f32, (1.0 - BETA2) as f32);
        let (sm, sv) = (scale_m as f32, scale_v as f32);
        let (eps, lr) = (EPS as f32, self.lr as f32);
        for s in &mut self.slots {
            let Some(g) = grads.get(&s.var) else { continue };
            let g = flat_f32(g)?;
            let mut theta = flat_f32(s.var.as_tensor())?;
            for (((t, m), v), g) in theta.iter_mut().zip(&mut s.m).zip(&mut s.v).zip(&g) {
                *m = (*m * b1 + 0.0) + (g * c1 + 0.0);
                *v = (*v * b2 + 0.0) + ((g * g) * c2 + 0.0);
                let m_hat = *m * sm + 0.0;
                let v_hat = *v * sv + 0.0;
                // candle multiplies theta by (1 - lr * weight_decay) = 1 first: exact, left out.
                let adjusted = m_hat / (v_hat.sqrt() * 1.0 + eps);
                *t -= adjusted * lr + 0.0;
            }
            let next = Tensor::from_vec(theta, s.var.shape(), s.var.device())?;
            s.var.set(&next)?;
        }
        Ok(())
    }

    /// The moments, in the order of the variables given to [`Adam::new`]: `[m_0, v_0, m_1, ...]`.
    pub fn moments(&self) -> Result<Vec<Tensor>> {
        let mut out = Vec::with_capacity(2 * self.slots.len());
        for s in &self.slots {
            for x in [&s.m, &s.v] {
                out.push(Tensor::from_vec(x.clone(), s.var.shape(), s.var.device())?);
            }
        }
        Ok(out)
    }

    /// Restores moments written by [`Adam::moments`] and the step count; all or nothing.
    pub fn restore(&mut self, moments: &[Tensor], steps: usize) -> Result<()> {
        if moments.len() != 2 * self.slots.len() {
            return Err(Error::Checkpoint(format!(
                "optimizer state has {} moments, the model needs {}",
                moments.len(),
                2 * self.slots.len()
            )));
        }
        for (k, s) in self.slots.iter().enumerate() {
            for t in &moments[2 * k..2 * k + 2] {
                if t.dims() != s.var.dims() {
                    return Err(Error::Checkpoint(format!(
                        "optimizer moment {k} has shape {:?}, the model needs {:?}",
                        t.dims(),
                        s.var.dims()
                    )));
                }
            }
        }
        let mut read = Vec::with_capacity(moments.len());
        for t in moments {
            read.push(flat_f32(t)?);
        }
        let mut read = read.into_iter();
        for s in &mut self.slots {
            s.m = read.next().expect("two moments a slot, checked above");
            s.v = read.next().expect("two moments a slot, checked above");
        }
        self.step_t = steps;
        Ok(())
    }
}
