//! The roofline of the update round (issue 32): the FLOPs one MADDPG update round does, from
//! the nets' shapes, and the core's f32 multiply-add peak, measured by a microbenchmark in the
//! same run, so that `bench` reports the fraction of the machine the round reaches.
//!
//! The count is the matmuls of the fast engine (`src/learn/maddpg/fast.rs`), two FLOPs per
//! multiply-add; bias, ReLU, tanh, Adam and the soft updates are O(parameters + batch x width)
//! and left out. Per chaser and batch row, with `fwd(D) = sum_k d_k d_(k+1)` for widths D:
//! - critic step: the target actor forward (once per round for all critics), the target critic
//!   forward, the critic forward and its backward for the weights (dW every layer, dA every
//!   layer but the input's);
//! - actor step: the actor forward, the critic forward at its action, the critic backward for its
//!   input only (dA of the upper layers, and of the input layer only the actor's own two action
//!   columns), and the actor backward for the weights.
//!
//! ```
//! use maddpg_e::experiments::roofline::update_round_flops;
//! use maddpg_e::world::Team;
//! // Three chasers, hidden 64, batch 1024: 60,800 multiply-adds per chaser and row (the test
//! // in tests/experiments.rs counts them by hand), 0.374 GFLOP.
//! let f = update_round_flops(Team::default(), 64, 1024);
//! assert_eq!(f, 2.0 * 60_800.0 * 3.0 * 1024.0);
//! ```

use crate::env::world::Team;
use crate::learn::maddpg::{actor_dims, critic_dims};
use crate::learn::replay::ACT_DIM;

/// Multiply-adds of a forward pass per row.
fn fwd(d: &[usize]) -> usize {
    d.windows(2).map(|w| w[0] * w[1]).sum()
}

/// Multiply-adds of a backward pass per row: dW of every layer if `params`, dA of every layer
/// but the first, and `input_cols` columns of the first's.
fn bwd(d: &[usize], params: bool, input_cols: usize) -> usize {
    let da_inner: usize = d.windows(2).skip(1).map(|w| w[0] * w[1]).sum();
    usize::from(params) * fwd(d) + da_inner + input_cols * d[1]
}

/// FLOPs (2 per multiply-add) of one update round of `team`'s chasers at `batch`.
pub fn update_round_flops(team: Team, hidden: usize, batch: usize) -> f64 {
    let (a, c) = (actor_dims(team, hidden), critic_dims(team, hidden));
    let critic_step = fwd(&a) + fwd(&c) + fwd(&c) + bwd(&c, true, 0);
    // dQ_i/da_i: the critic's input gradient in chaser i's own action columns only.
    let actor_step = fwd(&a) + fwd(&c) + bwd(&c, false, ACT_DIM) + bwd(&a, true, 0);
    2.0 * ((critic_step + actor_step) * team.chasers * batch) as f64
}

/// Independent accumulators of the AVX-512, AVX2 and portable kernels: enough to cover the FMA
/// latency (4-5 cycles) times two issue ports. (The SIMD128 kernel has the product kernel's 8,
/// as many as V8 keeps in registers.)
const ACC: usize = 12;

/// `iters` rounds of one multiply-add on each of `ACC` vectors of 16 lanes, portable Rust (the
/// compiler vectorises it with what the build targets; no FMA is assumed, so the multiply and
/// the add count apart); returns a checksum.
fn portable(iters: usize) -> f32 {
    let mut acc = [[1.0f32; 16]; ACC];
    let (m, a) = (0.999_999f32, 1e-7f32);
    for _ in 0..iters {
        for v in acc.iter_mut() {
            for x in v.iter_mut() {
                *x = *x * m + a;
            }
        }
        std::hint::black_box(&mut acc);
    }
    acc.iter().flatten().sum()
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::ACC;
    use std::arch::x86_64::*;

    /// The same on AVX2 + FMA: `ACC` accumulators of 8 lanes.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn avx2(iters: usize) -> f32 {
        let (m, a) = (_mm256_set1_ps(0.999_999), _mm256_set1_ps(1e-7));
        let mut acc = [_mm256_set1_ps(1.0); ACC];
        for _ in 0..iters {
            for v in acc.iter_mut() {
                *v = _mm256_fmadd_ps(*v, m, a);
            }
        }
        let mut out = [0f32; 8];
        let mut s = _mm256_setzero_ps();
        for v in acc {
            s = _mm256_add_ps(s, v);
        }
        _mm256_storeu_ps(out.as_mut_ptr(), s);
        out.iter().sum()
    }

    /// The same on AVX-512: `ACC` accumulators of 16 lanes.
    #[target_feature(enable = "avx512f")]
    pub unsafe fn avx512(iters: usize) -> f32 {
        let (m, a) = (_mm512_set1_ps(0.999_999), _mm512_set1_ps(1e-7));
        let mut acc = [_mm512_set1_ps(1.0); ACC];
        for _ in 0..iters {
            for v in acc.iter_mut() {
                *v = _mm512_fmadd_ps(*v, m, a);
            }
        }
        let mut s = _mm512_setzero_ps();
        for v in acc {
            s = _mm512_add_ps(s, v);
        }
        _mm512_reduce_add_ps(s)
    }
}

/// The peak of WebAssembly SIMD, which has no fused multiply-add: the inner step of the
/// product kernel (`matmul::simd128`'s 4 x 8 register block) with its operands in the
/// first-level cache, `iters` steps. Each step loads two vectors of B and broadcasts four
/// values of A, then does the kernel's own multiply-add (`madd`: a multiply and an add, or in
/// the relaxed build the relaxed multiply-add) on each of 8 accumulators. The multiply is off
/// the accumulators' chains, as in a product: a chain through both (`acc = acc m + a`, this
/// function until 2026-12-24) is bound by the multiply's and the add's latency over the 8
/// chains V8 keeps in registers, and measured 32-38 GFLOP/s on a Zen 5 core where the
/// products ran at 45-54, a "peak" below what it bounds.
#[cfg(target_arch = "wasm32")]
#[inline(never)]
fn simd128(iters: usize) -> f32 {
    use crate::learn::matmul::{simd128::madd, RELAXED};
    use core::arch::wasm32::*;
    // 64 steps of the block: B's 64 rows of 8 columns and A's 4 rows of 64 (2 KiB, 1 KiB).
    const P: usize = SIMD_STEPS;
    let b = [1e-3f32; P * 8];
    let a = [1e-3f32; 4 * P];
    let mut acc = [[f32x4_splat(0.0); 2]; 4];
    for _ in 0..iters.div_ceil(P) {
        // Through `black_box`, so that the compiler cannot fold the loads across passes.
        let (a, b) = std::hint::black_box((a.as_ptr(), b.as_ptr()));
        for p in 0..P {
            // SAFETY: p < P keeps every read inside the two arrays.
            unsafe {
                let bv = [
                    v128_load(b.add(p * 8) as *const v128),
                    v128_load(b.add(p * 8 + 4) as *const v128),
                ];
                for (r, row) in acc.iter_mut().enumerate() {
                    let av = f32x4_splat(*a.add(r * P + p));
                    for (s, y) in row.iter_mut().zip(&bv) {
                        *s = madd::<{ RELAXED }>(av, *y, *s);
                    }
                }
            }
        }
    }
    let s = acc
        .iter()
        .flatten()
        .fold(f32x4_splat(0.0), |s, v| f32x4_add(s, *v));
    f32x4_extract_lane::<0>(s)
        + f32x4_extract_lane::<1>(s)
        + f32x4_extract_lane::<2>(s)
        + f32x4_extract_lane::<3>(s)
}

/// Which kernel [`fma_peak_gflops`] ran: `avx512`, `avx2-fma`, `simd128`, `simd128-relaxed`
/// or `portable`.
pub fn peak_kernel() -> &'static str {
    if cfg!(target_arch = "wasm32") {
        return crate::learn::matmul::kernel_name();
    }
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return "avx512";
        }
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            return "avx2-fma";
        }
    }
    "portable"
}

/// Steps of the SIMD128 kernel's block per pass over its operands (see `simd128`).
const SIMD_STEPS: usize = 64;

/// The FLOPs of one run of `iters` of [`peak_kernel`]'s kernel `kernel`: for the 12 vectors of
/// `avx512`, `avx2-fma` and `portable` one multiply-add (2 FLOPs) a lane and iteration; for
/// `simd128` whole passes of 64 steps of 8 accumulators of 4 lanes. Counted in f64: in wasm
/// `usize` has 32 bits, and a tenth of a second at 50 GFLOP/s overflows it (until 2026-12-24 a
/// longer run's peak came out wrapped).
///
/// ```
/// use maddpg_e::experiments::roofline::peak_flops;
/// assert_eq!(peak_flops("avx512", 10), 10.0 * 12.0 * 16.0 * 2.0);
/// // 65 steps are two passes of 64.
/// assert_eq!(peak_flops("simd128", 65), 2.0 * 64.0 * 8.0 * 4.0 * 2.0);
/// ```
pub fn peak_flops(kernel: &str, iters: usize) -> f64 {
    let lanes = match kernel {
        "simd128" | "simd128-relaxed" => {
            return iters.div_ceil(SIMD_STEPS) as f64 * (SIMD_STEPS * 8 * 4 * 2) as f64;
        }
        "avx2-fma" => 8,
        _ => 16,
    };
    iters as f64 * (ACC * lanes * 2) as f64
}

/// One run of the widest kernel this core has: (FLOPs, checksum).
fn kernel(iters: usize) -> (f64, f32) {
    let name = peak_kernel();
    let sum = match name {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the feature was detected at run time just above.
        "avx512" => unsafe { x86::avx512(iters) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        "avx2-fma" => unsafe { x86::avx2(iters) },
        #[cfg(target_arch = "wasm32")]
        "simd128" | "simd128-relaxed" => simd128(iters),
        _ => portable(iters),
    };
    (peak_flops(name, iters), sum)
}

/// The core's f32 multiply-add peak in GFLOP/s: the best of `repeats` runs of about `seconds`
/// / `repeats` each of [`peak_kernel`]'s kernel, on the calling thread.
pub fn fma_peak_gflops(clock: &dyn Fn() -> f64, seconds: f64, repeats: usize) -> f64 {
    // Calibrate the iteration count on a short run first.
    let mut iters = 1 << 12;
    loop {
        let t0 = clock();
        std::hint::black_box(kernel(iters));
        let dt = clock() - t0;
        if dt > 0.01 || iters > 1 << 30 {
            iters = ((iters as f64) * (seconds / repeats.max(1) as f64) / dt.max(1e-9)).max(1.0)
                as usize;
            break;
        }
        iters *= 4;
    }
    let mut best = 0f64;
    for _ in 0..repeats.max(1) {
        let t0 = clock();
        let (flops, sum) = kernel(iters);
        let dt = clock() - t0;
        std::hint::black_box(sum);
        best = best.max(flops / dt.max(1e-12) / 1e9);
    }
    best
}

/// GFLOP/s of the build's matrix product alone ([`crate::learn::matmul::product`]) on the
/// three products of a hidden layer at batch `rows` (64 -> 64): the forward `Z = X W`, the
/// weight gradient `X^T dZ` and the input gradient `dZ W^T`, each for about `seconds`.
pub fn matmul_gflops(
    clock: &dyn Fn() -> f64,
    rows: usize,
    seconds: f64,
) -> [(&'static str, f64); 3] {
    use crate::learn::matmul::{product, Operand};
    let w = 64;
    let mut rng = crate::rng::Rng::new(3);
    let mut x = vec![0f32; rows * w];
    let mut m = vec![0f32; w * w];
    let mut dz = vec![0f32; rows * w];
    rng.fill_uniform(&mut x, 1.0);
    rng.fill_uniform(&mut m, 1.0);
    rng.fill_uniform(&mut dz, 1.0);
    let mut out = vec![0f32; rows * w];
    let mut pack = Vec::new();
    let flops = 2.0 * (rows * w * w) as f64;
    let mut time = |f: &mut dyn FnMut(&mut [f32], &mut Vec<f32>)| {
        let (mut n, t0) = (0usize, clock());
        while n < 3 || clock() - t0 < seconds {
            f(&mut out, &mut pack);
            n += 1;
        }
        flops * n as f64 / (clock() - t0).max(1e-12) / 1e9
    };
    let z = time(&mut |o, p| {
        product(
            (rows, w, w),
            o,
            Operand::rows(&x, w),
            Operand::rows(&m, w),
            p,
        )
    });
    let dw = time(&mut |o, p| {
        product(
            (w, w, rows),
            o,
            Operand::rows(&x, w).t(),
            Operand::rows(&dz, w),
            p,
        )
    });
    let da = time(&mut |o, p| {
        product(
            (rows, w, w),
            o,
            Operand::rows(&dz, w),
            Operand::rows(&m, w).t(),
            p,
        )
    });
    [
        ("forward", z),
        ("weight_gradient", dw),
        ("input_gradient", da),
    ]
}
