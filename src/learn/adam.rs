//! Adam (Kingma and Ba 2015) whose moments can be saved and restored, so that a resumed run
//! continues exactly where it stopped.
//!
//! candle's `AdamW` keeps its moments private, so a checkpoint could not hold them. This is the
//! same arithmetic as candle-nn 0.11's `AdamW::step` with `weight_decay: 0` (plain Adam, as in
//! openai/maddpg), operation for operation, so runs are bit-identical to the ones made with it
//! (`tests/learners.rs` checks one step against candle's):
//!
//! `m = beta1 m + (1 - beta1) g`, `v = beta2 v + (1 - beta2) g^2`,
//! `theta -= lr (m / (1 - beta1^t)) / (sqrt(v / (1 - beta2^t)) + eps)`.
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

/// candle-nn's `ParamsAdamW` defaults (PyTorch's): beta1 0.9, beta2 0.999, eps 1e-8.
const BETA1: f64 = 0.9;
const BETA2: f64 = 0.999;
const EPS: f64 = 1e-8;

/// One parameter and its two moments.
struct Slot {
    var: Var,
    m: Var,
    v: Var,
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
                let zeros = || Var::zeros(var.shape(), var.dtype(), var.device());
                Ok(Slot {
                    m: zeros()?,
                    v: zeros()?,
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
        for s in &self.slots {
            let Some(g) = grads.get(&s.var) else { continue };
            let next_m = ((s.m.as_tensor() * BETA1)? + (g * (1.0 - BETA1))?)?;
            let next_v = ((s.v.as_tensor() * BETA2)? + (g.sqr()? * (1.0 - BETA2))?)?;
            let m_hat = (&next_m * scale_m)?;
            let v_hat = (&next_v * scale_v)?;
            // candle multiplies theta by (1 - lr * weight_decay) = 1 first: exact, so left out.
            let adjusted = (m_hat / (v_hat.sqrt()? + EPS)?)?;
            let next_theta = (s.var.as_tensor() - (adjusted * self.lr)?)?;
            s.m.set(&next_m)?;
            s.v.set(&next_v)?;
            s.var.set(&next_theta)?;
        }
        Ok(())
    }

    /// The moments, in the order of the variables given to [`Adam::new`]: `[m_0, v_0, m_1, ...]`.
    pub fn moments(&self) -> Vec<Tensor> {
        self.slots
            .iter()
            .flat_map(|s| [s.m.as_tensor().clone(), s.v.as_tensor().clone()])
            .collect()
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
        for (k, s) in self.slots.iter().enumerate() {
            s.m.set(&moments[2 * k])?;
            s.v.set(&moments[2 * k + 1])?;
        }
        self.step_t = steps;
        Ok(())
    }
}
