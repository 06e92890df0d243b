//! A hand-written forward and backward pass for one chaser's MLP of a
//! [`crate::learn::nets::BatchedMlp`] (f32, ReLU between layers, linear output), for the learners'
//! update round.
//!
//! candle spends most of a small network's time outside the matmuls: one allocation and one
//! pass per operation (bias add, ReLU, its backward, broadcasts, copies). Here each layer is one
//! matrix product ([`crate::learn::matmul`]: the `gemm` crate's AVX-512 or AVX2 kernels
//! natively, our own SIMD128 kernel in wasm) plus one fused pass for bias and ReLU; the backward
//! pass is two matmuls and one fused pass per layer. Inputs can be strided views (chaser i's
//! columns of a batch row), so nothing is copied to call it. `tests/learners.rs` checks forward
//! values, gradients and a whole update round against the candle path.
//!
//! ```
//! use maddpg_e::fastmlp::{forward, Layers, Scratch, View};
//! // One layer 2 -> 1 for one chaser: y = 3 x0 - x1 + 0.5.
//! let layers = Layers { dims: vec![2, 1], w: vec![vec![3.0, -1.0]], b: vec![vec![0.5]], n: 1 };
//! let x = [1.0f32, 2.0, 0.0, 1.0];
//! let mut scratch = Scratch::default();
//! let trace = forward(&layers, 0, View { data: &x, offset: 0, stride: 2 }, 2, &mut scratch);
//! assert_eq!(trace.output(), &[1.5, -0.5]);
//! ```

use std::ops::Range;

use candle_core::backprop::GradStore;
use candle_core::{Device, Tensor};
use candle_nn::VarMap;

use crate::error::{Error, Result};
use crate::learn::matmul::{self, Operand};
use crate::learn::nets::flat_f32;

/// Every layer's weights and biases of `n` chasers' MLPs, as plain f32 (candle's layout:
/// weight `[n, in, out]` row-major, bias `[n, 1, out]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Layers {
    /// Widths, input first.
    pub dims: Vec<usize>,
    /// Per layer, `n * in * out` weights.
    pub w: Vec<Vec<f32>>,
    /// Per layer, `n * out` biases.
    pub b: Vec<Vec<f32>>,
    pub n: usize,
}

impl Layers {
    /// Copies the parameters named `PREFIX.lK.weight` / `PREFIX.lK.bias` out of `vm`.
    pub fn read(vm: &VarMap, prefix: &str, n: usize, dims: &[usize]) -> Result<Layers> {
        let data = vm.data().lock().expect("var map lock");
        let get = |name: String| -> Result<Vec<f32>> {
            let v = data
                .get(&name)
                .ok_or_else(|| Error::Checkpoint(format!("the network lacks {name}")))?;
            flat_f32(v.as_tensor())
        };
        let mut w = Vec::new();
        let mut b = Vec::new();
        for k in 0..dims.len() - 1 {
            w.push(get(format!("{prefix}.l{k}.weight"))?);
            b.push(get(format!("{prefix}.l{k}.bias"))?);
        }
        Ok(Layers {
            dims: dims.to_vec(),
            w,
            b,
            n,
        })
    }

    fn weight(&self, k: usize, chaser: usize) -> &[f32] {
        let size = self.dims[k] * self.dims[k + 1];
        &self.w[k][chaser * size..(chaser + 1) * size]
    }

    fn bias(&self, k: usize, chaser: usize) -> &[f32] {
        let out = self.dims[k + 1];
        &self.b[k][chaser * out..(chaser + 1) * out]
    }
}

/// Buffers handed out and taken back, so that an update round allocates nothing once warm
/// (fresh 256 KiB buffers cost page faults: 20 % of a batch-1024 round natively).
#[derive(Debug, Default)]
pub struct Scratch {
    free: Vec<Vec<f32>>,
    /// The matrix kernel's own buffer ([`matmul::product`]).
    pack: Vec<f32>,
}

impl Scratch {
    /// A buffer of `len` zeros.
    pub fn take(&mut self, len: usize) -> Vec<f32> {
        let mut v = self.fitting(len);
        v.clear();
        v.resize(len, 0.0);
        v
    }

    /// A buffer of `len` floats left as they were (stale values), for outputs that are written
    /// whole (a matmul that does not read its destination, a copy): no pass to zero it.
    pub fn take_any(&mut self, len: usize) -> Vec<f32> {
        let mut v = self.fitting(len);
        if v.len() >= len {
            v.truncate(len);
        } else {
            v.resize(len, 0.0);
        }
        v
    }

    /// The free buffer of exactly `len` floats given back last, else the shortest one that is
    /// longer, else a new one. Once warm every request finds its size, so nothing is zeroed or
    /// allocated again: growing a shorter buffer zeroes its new part, which was 8 % of a
    /// batch-1024 round natively when buffers of every size came off one stack.
    fn fitting(&mut self, len: usize) -> Vec<f32> {
        let exact = self.free.iter().rposition(|v| v.len() == len);
        let longer = || {
            (self.free.iter().enumerate())
                .filter(|(_, v)| v.len() > len)
                .min_by_key(|(_, v)| v.len())
                .map(|(i, _)| i)
        };
        match exact.or_else(longer) {
            Some(i) => self.free.swap_remove(i),
            None => Vec::new(),
        }
    }

    /// Takes a buffer back.
    pub fn give(&mut self, v: Vec<f32>) {
        self.free.push(v);
    }

    /// Takes back a forward pass's buffers.
    pub fn recycle(&mut self, t: Trace) {
        for o in t.outs {
            self.give(o);
        }
    }

    /// Takes back a backward pass's gradients.
    pub fn recycle_grads(&mut self, g: Grads) {
        for v in g.w.into_iter().chain(g.b) {
            self.give(v);
        }
    }
}

/// Rows of a matrix inside a larger buffer: row r, column c at `offset + r * stride + c`.
#[derive(Clone, Copy, Debug)]
pub struct View<'a> {
    pub data: &'a [f32],
    pub offset: usize,
    pub stride: usize,
}

/// What the backward pass needs of a forward pass: each layer's output (after ReLU for hidden
/// layers, whose positive entries are also the ReLU's mask).
#[derive(Clone, Debug)]
pub struct Trace {
    chaser: usize,
    rows: usize,
    /// `outs[k]`: layer k's output, `rows x dims[k + 1]`.
    outs: Vec<Vec<f32>>,
}

impl Trace {
    /// The network's output, `rows x dims.last()`, row-major.
    pub fn output(&self) -> &[f32] {
        self.outs.last().expect("at least one layer")
    }
}

/// One chaser's gradients: per layer, weight `in * out` and bias `out`.
#[derive(Clone, Debug)]
pub struct Grads {
    pub w: Vec<Vec<f32>>,
    pub b: Vec<Vec<f32>>,
}

/// Outputs kept in registers by [`row_times`]: 32 floats, eight SIMD128 vectors (callgrind,
/// native: 22.2 k instructions an action; 16 gave 26.0 k, 64 spill registers and gave 24.7 k).
const ROW_BLOCK: usize = 32;

/// `z += a W` for one input row `a` (`W`: `a.len() x z.len()`, row-major; `z` starts at zeros).
/// Each block of 32 outputs is accumulated over all inputs in a local array that the compiler
/// keeps in vector registers, so an input costs one load, multiply and add per 4 outputs
/// instead of also a load and a store of `z`. Inputs at 0 are skipped. Every output adds the
/// same products in the same order (input 0 first) as the plain loop, so the result is the
/// same to the bit.
fn row_times(a: &[f32], w: &[f32], z: &mut [f32]) {
    let dout = z.len();
    let full = dout - dout % ROW_BLOCK;
    for j in (0..full).step_by(ROW_BLOCK) {
        let mut acc = [0.0f32; ROW_BLOCK];
        for (xi, wrow) in a.iter().zip(w.chunks_exact(dout)) {
            if *xi == 0.0 {
                continue;
            }
            let wb: &[f32; ROW_BLOCK] = wrow[j..j + ROW_BLOCK].try_into().expect("a block");
            for (s, wij) in acc.iter_mut().zip(wb) {
                *s += xi * wij;
            }
        }
        z[j..j + ROW_BLOCK].copy_from_slice(&acc);
    }
    if full < dout {
        // The rest (the output layer's 2 actions): the plain loop.
        for (xi, wrow) in a.iter().zip(w.chunks_exact(dout)) {
            if *xi == 0.0 {
                continue;
            }
            for (zj, wij) in z[full..].iter_mut().zip(&wrow[full..]) {
                *zj += xi * wij;
            }
        }
    }
}

/// Chaser `chaser`'s forward pass on `rows` input rows.
pub fn forward(l: &Layers, chaser: usize, x: View, rows: usize, s: &mut Scratch) -> Trace {
    let last = l.dims.len() - 2;
    let mut outs: Vec<Vec<f32>> = Vec::with_capacity(last + 1);
    for k in 0..=last {
        let (din, dout) = (l.dims[k], l.dims[k + 1]);
        let mut z = if rows == 1 {
            s.take(dout) // accumulated below
        } else {
            s.take_any(rows * dout) // written whole by the matmul
        };
        if rows == 1 {
            // One row (acting): `row_times` beats the kernel's set-up for a vector. It skips
            // an input at 0 (a ReLU's: about half of a hidden layer's): z starts at +0 and
            // never becomes -0, so z + 0 w = z to the bit.
            let a = match k {
                0 => &x.data[x.offset..x.offset + din],
                _ => &outs[k - 1][..],
            };
            row_times(a, l.weight(k, chaser), &mut z);
        } else {
            let (a, ars) = match k {
                0 => (&x.data[x.offset..], x.stride),
                _ => (&outs[k - 1][..], din),
            };
            matmul::product(
                (rows, dout, din),
                &mut z,
                Operand::rows(a, ars),
                Operand::rows(l.weight(k, chaser), dout),
                &mut s.pack,
            );
        }
        let bias = l.bias(k, chaser);
        // Branch-free loops, so that they vectorise.
        for row in z.chunks_exact_mut(dout) {
            if k < last {
                for (v, b) in row.iter_mut().zip(bias) {
                    // ReLU as a compare and select: `f32::max` must return the operand that
                    // is not NaN, which wasm's `f32.max` does not, so in wasm it became a call
                    // to `fmaxf` per element (10 % of `bench`'s time under Node). Same values:
                    // v + b is never -0 for a bias that is not +-0, and NaN gives 0 either way.
                    let y = *v + b;
                    *v = if y > 0.0 { y } else { 0.0 };
                }
            } else {
                for (v, b) in row.iter_mut().zip(bias) {
                    *v += b;
                }
            }
        }
        outs.push(z);
    }
    Trace { chaser, rows, outs }
}

/// The backward pass from `d_out` (the loss's gradient by the output, `rows x dims.last()`):
/// the parameters' gradients, and, with `input_cols`, the gradient by those columns of the
/// input (`rows x input_cols.len()`, row-major; `0..dims[0]` for all of it). Each entry is the
/// same sum in the same order whichever columns are asked for: an actor's step needs only its
/// own two action columns of its critic's 60 (6 % of a round's products).
pub fn backward(
    l: &Layers,
    x: View,
    t: &Trace,
    d_out: &[f32],
    want_params: bool,
    input_cols: Option<Range<usize>>,
    s: &mut Scratch,
) -> (Option<Grads>, Option<Vec<f32>>) {
    let rows = t.rows;
    let nl = l.dims.len() - 1;
    let mut gw = vec![Vec::new(); nl];
    let mut gb = vec![Vec::new(); nl];
    let mut dz = s.take_any(d_out.len());
    dz.copy_from_slice(d_out);
    let mut d_input = None;
    for k in (0..nl).rev() {
        let (din, dout) = (l.dims[k], l.dims[k + 1]);
        let (a, ars) = match k {
            0 => (&x.data[x.offset..], x.stride),
            _ => (&t.outs[k - 1][..], din),
        };
        if want_params {
            // dW = A^T dZ: A^T(i, j) = A(j, i).
            let mut w = s.take_any(din * dout);
            matmul::product(
                (din, dout, rows),
                &mut w,
                Operand::rows(a, ars).t(),
                Operand::rows(&dz, dout),
                &mut s.pack,
            );
            let mut b = s.take(dout);
            for row in dz.chunks_exact(dout) {
                for (sum, v) in b.iter_mut().zip(row) {
                    *sum += v;
                }
            }
            gw[k] = w;
            gb[k] = b;
        }
        if k == 0 {
            if let Some(cols) = input_cols.clone() {
                // dX[:, cols] = dZ (W[cols, :])^T: the rows of W of those input columns.
                let w = &l.weight(k, t.chaser)[cols.start * dout..cols.end * dout];
                let mut dx = s.take_any(rows * cols.len());
                matmul::product(
                    (rows, cols.len(), dout),
                    &mut dx,
                    Operand::rows(&dz, dout),
                    Operand::rows(w, dout).t(),
                    &mut s.pack,
                );
                d_input = Some(dx);
            }
            break;
        }
        // dA = dZ W^T, then through the previous layer's ReLU (its output is > 0 where open).
        let mut da = s.take_any(rows * din);
        matmul::product(
            (rows, din, dout),
            &mut da,
            Operand::rows(&dz, dout),
            Operand::rows(l.weight(k, t.chaser), dout).t(),
            &mut s.pack,
        );
        // Into another buffer, both operands loaded first, and the choice as a bit mask: in
        // place, LLVM turned "keep g or write 0" into a masked store of the zeros
        // (`vmaskmovps`, slow on AMD's cores: 8 % of a batch-1024 round natively, `perf
        // annotate`), and a load of g inside the choice into masked loads, or, in the generic
        // build (SSE2, which has none), a branch per element (30 % of a round). Same values:
        // g where a > 0, else +0.
        let mut open = s.take_any(rows * din);
        for ((o, g), a) in open.iter_mut().zip(&da).zip(&t.outs[k - 1]) {
            let (g, a) = (g.to_bits(), *a);
            let keep = if a > 0.0 { u32::MAX } else { 0 };
            *o = f32::from_bits(g & keep);
        }
        s.give(da);
        s.give(std::mem::replace(&mut dz, open));
    }
    s.give(dz);
    let grads = want_params.then_some(Grads { w: gw, b: gb });
    (grads, d_input)
}

/// Puts the gradients of each of `n = grads.len()` networks into `store` as the batched
/// `[n, in, out]` / `[n, 1, out]` tensors of the variables `PREFIX.lK.*` in `vm`.
pub fn store_grads(
    store: &mut GradStore,
    vm: &VarMap,
    prefix: &str,
    dims: &[usize],
    grads: &[Grads],
) -> Result<()> {
    let n = grads.len();
    let data = vm.data().lock().expect("var map lock");
    let var = |name: String| {
        data.get(&name)
            .ok_or_else(|| Error::Checkpoint(format!("the network lacks {name}")))
    };
    for k in 0..dims.len() - 1 {
        let (din, dout) = (dims[k], dims[k + 1]);
        let (mut w, mut b) = (
            Vec::with_capacity(n * din * dout),
            Vec::with_capacity(n * dout),
        );
        for g in grads {
            w.extend_from_slice(&g.w[k]);
            b.extend_from_slice(&g.b[k]);
        }
        let wt = Tensor::from_vec(w, (n, din, dout), &Device::Cpu)?;
        let bt = Tensor::from_vec(b, (n, 1, dout), &Device::Cpu)?;
        store.insert(var(format!("{prefix}.l{k}.weight"))?.as_tensor(), wt);
        store.insert(var(format!("{prefix}.l{k}.bias"))?.as_tensor(), bt);
    }
    Ok(())
}
