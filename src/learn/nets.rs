//! Batched multilayer perceptrons: one network per chaser, all chasers in one tensor.
//!
//! Layer k of a [`BatchedMlp`] for `n` chasers is a weight `[n, in, out]` and a bias
//! `[n, 1, out]`, so `x [n or 1, B, in] -> [n, B, out]` is one batched matmul for all chasers
//! (the browser spends most of its time here). Parameters are named `PREFIX.lK.weight` and
//! `PREFIX.lK.bias` through `VarBuilder` prefixes, and initialised from the project's seeded
//! RNG ([`init_mlp`]) because candle's own CPU RNG cannot be seeded. The init is PyTorch's
//! `nn.Linear` default: weights and biases uniform in +-1/sqrt(fan_in).
//!
//! ```
//! use candle_core::{DType, Device, Tensor};
//! use candle_nn::{VarBuilder, VarMap};
//! use maddpg_e::nets::{init_mlp, BatchedMlp};
//! use maddpg_e::rng::Rng;
//! let vm = VarMap::new();
//! init_mlp(&vm, "actor", 3, &[18, 64, 64, 2], &mut Rng::new(1)).unwrap();
//! let vb = VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu);
//! let actor = BatchedMlp::new(vb.pp("actor"), 3, &[18, 64, 64, 2]).unwrap();
//! let x = Tensor::zeros((3, 5, 18), DType::F32, &Device::Cpu).unwrap();
//! assert_eq!(actor.forward(&x).unwrap().dims(), &[3, 5, 2]);
//! ```

use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{VarBuilder, VarMap};

use crate::error::Result;
use crate::rng::Rng;

/// `n` independent MLPs with ReLU between layers and a linear output.
#[derive(Clone, Debug)]
pub struct BatchedMlp {
    layers: Vec<(Tensor, Tensor)>,
}

/// Creates the seeded parameters of an MLP of widths `dims` for `n` chasers under `prefix`.
pub fn init_mlp(vm: &VarMap, prefix: &str, n: usize, dims: &[usize], rng: &mut Rng) -> Result<()> {
    let mut data = vm.data().lock().expect("var map lock");
    for (k, w) in dims.windows(2).enumerate() {
        let (fan_in, fan_out) = (w[0], w[1]);
        let bound = 1.0 / (fan_in as f64).sqrt();
        let mut weight = vec![0f32; n * fan_in * fan_out];
        rng.fill_uniform(&mut weight, bound);
        let mut bias = vec![0f32; n * fan_out];
        rng.fill_uniform(&mut bias, bound);
        let weight = Tensor::from_vec(weight, (n, fan_in, fan_out), &Device::Cpu)?;
        let bias = Tensor::from_vec(bias, (n, 1, fan_out), &Device::Cpu)?;
        data.insert(format!("{prefix}.l{k}.weight"), Var::from_tensor(&weight)?);
        data.insert(format!("{prefix}.l{k}.bias"), Var::from_tensor(&bias)?);
    }
    Ok(())
}

impl BatchedMlp {
    /// Fetches the layers from `vb` (already under the network's prefix).
    pub fn new(vb: VarBuilder, n: usize, dims: &[usize]) -> Result<BatchedMlp> {
        let mut layers = Vec::with_capacity(dims.len() - 1);
        for (k, w) in dims.windows(2).enumerate() {
            let weight = vb.get_with_hints_dtype(
                (n, w[0], w[1]),
                &format!("l{k}.weight"),
                candle_nn::Init::Const(0.0),
                DType::F32,
            )?;
            let bias = vb.get_with_hints_dtype(
                (n, 1, w[1]),
                &format!("l{k}.bias"),
                candle_nn::Init::Const(0.0),
                DType::F32,
            )?;
            layers.push((weight, bias));
        }
        Ok(BatchedMlp { layers })
    }

    /// `x [n or 1, B, in] -> [n, B, out]`.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let last = self.layers.len() - 1;
        let mut h = x.clone();
        for (k, (w, b)) in self.layers.iter().enumerate() {
            h = h.broadcast_matmul(w)?.broadcast_add(b)?;
            if k < last {
                h = h.relu()?;
            }
        }
        Ok(h)
    }
}

/// Copies every parameter of `from` into the same-named one of `to` (`tau = 1`), or moves `to`
/// a step `tau` towards `from`: eq. 9, `theta' <- tau theta + (1 - tau) theta'`.
pub fn soft_update(from: &VarMap, to: &VarMap, tau: f64) -> Result<()> {
    let src = from.data().lock().expect("var map lock");
    let dst = to.data().lock().expect("var map lock");
    for (name, var) in src.iter() {
        let Some(target) = dst.get(name) else {
            return Err(crate::Error::Checkpoint(format!(
                "target network lacks {name}"
            )));
        };
        let next = if tau >= 1.0 {
            var.as_tensor().copy()?
        } else {
            // One pass for what candle did in three tensor ops, with its roundings: each
            // tensor times a float is its `affine`, `x * (c as f32) + 0.0`.
            let (t, keep) = (tau as f32, (1.0 - tau) as f32);
            let mut theta = flat_f32(target.as_tensor())?;
            for (y, x) in theta.iter_mut().zip(flat_f32(var.as_tensor())?) {
                *y = (x * t + 0.0) + (*y * keep + 0.0);
            }
            Tensor::from_vec(theta, target.shape(), target.device())?
        };
        target.set(&next)?;
    }
    Ok(())
}

/// A tensor's elements as f32, row-major (an error in words for another dtype).
pub fn flat_f32(t: &Tensor) -> Result<Vec<f32>> {
    if t.dtype() != DType::F32 {
        return Err(crate::Error::Checkpoint(format!(
            "expected f32 parameters, found {:?}",
            t.dtype()
        )));
    }
    Ok(t.flatten_all()?.to_vec1::<f32>()?)
}

/// Scales each chaser's slice of each gradient down to norm `max_norm` where it is larger
/// (openai/maddpg's `clip_by_norm` per variable; a batched variable holds every chaser's, so
/// the norm is taken per leading index). candle has no clipping: this works on the `GradStore`.
/// Returns the norm of all of a chaser's gradients before clipping, averaged over chasers (the
/// learners' report), from the same sums of squares.
pub fn clip_grad_norm(
    grads: &mut candle_core::backprop::GradStore,
    vars: &[Var],
    max_norm: f64,
) -> Result<f64> {
    // (A variable without a leading axis fails `g.dim(0)` below with an error, as before.)
    let chasers = vars
        .first()
        .and_then(|v| v.dims().first().copied())
        .unwrap_or(1);
    let mut total = vec![0f64; chasers];
    for var in vars {
        let Some(g) = grads.get(var.as_tensor()) else {
            continue;
        };
        let n = g.dim(0)?;
        let sq = g.sqr()?.reshape((n, ()))?.sum_keepdim(1)?; // [n, 1]
        for (t, p) in total.iter_mut().zip(sq.flatten_all()?.to_vec1::<f32>()?) {
            *t += p as f64;
        }
        let norms = sq.sqrt()?;

        // min(1, max_norm / norm), with a floor on the norm so that zero stays zero.
        let scale = (norms.clamp(1e-12, f64::INFINITY)?.recip()? * max_norm)?.clamp(0.0, 1.0)?;
        let mut shape = vec![n];
        shape.resize(g.rank(), 1);
        let clipped = g.broadcast_mul(&scale.reshape(shape)?)?;
        grads.insert(var.as_tensor(), clipped);
    }
    Ok(total.iter().map(|s| s.sqrt()).sum::<f64>() / chasers as f64)
}

/// The variables of `vm` in name order (a stable order for optimizers and checkpoints).
pub fn sorted_vars(vm: &VarMap) -> Vec<(String, Var)> {
    let data = vm.data().lock().expect("var map lock");
    let mut v: Vec<(String, Var)> = data.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

/// A copy of `vm`'s variables under the same names (a target network's start).
pub fn copy_vars(vm: &VarMap) -> Result<VarMap> {
    let out = VarMap::new();
    {
        let mut data = out.data().lock().expect("var map lock");
        for (name, var) in sorted_vars(vm) {
            data.insert(name, Var::from_tensor(&var.as_tensor().copy()?)?);
        }
    }
    Ok(out)
}

/// The `n` batched MLPs of widths `dims` whose variables `PREFIX.lK.*` live in `vm`.
pub fn mlp_in(vm: &VarMap, prefix: &str, n: usize, dims: &[usize]) -> Result<BatchedMlp> {
    let vb = VarBuilder::from_varmap(vm, DType::F32, &Device::Cpu);
    BatchedMlp::new(vb.pp(prefix), n, dims)
}
