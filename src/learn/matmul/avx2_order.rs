//! The AVX-512 build's products with the AVX2 build's bits (native, the `avx512` feature, on by
//! default).
//!
//! `gemm` reaches an output by one of two kinds of code. Its packed microkernel sums each
//! output in one fused multiply-add chain over the inner index, in order, whatever its vector
//! width: with every call's inner index at most [`super::GEMM_KC`] long (so `gemm` never cuts it
//! into cache blocks of its own), its AVX-512 and AVX2 microkernels give the same bits. Its
//! two narrow paths do not: the "horizontal" kernel (outputs `m n <= 256` with both operands
//! contiguous along the inner index) and the row-major matrix-vector product (`m` or `n` of
//! 1, the other operand contiguous along the inner index) keep one partial sum per vector lane
//! and add the lanes at the end, 16 lanes with AVX-512 and 8 with AVX2, so their sums differ
//! (the critic's output layer, `B x 64 -> B x 1`, at every batch; the input gradient by an
//! actor's two action columns below 129 rows).
//!
//! So on a CPU where `gemm` takes its AVX-512 code, [`product`] sends the calls that would take
//! those two paths to `gemm`'s AVX2 code instead: the same generic driver
//! (`gemm_common::gemm::gemm_basic_generic`) with the AVX2 kernels' tables, which is what
//! `gemm` itself runs on a CPU without AVX-512. Those calls are under 1 % of a round's FLOPs
//! (the critics' output layers' forward pass, 64 inputs and one output): they cost 2-5 % of the
//! AVX-512 kernels' update round (docs/BENCHMARKS.md), and the build keeps the rest of its speed.
//! `tests/matmul.rs` compares the two on every shape of the nets' passes, and the committed
//! runs replay byte for byte in this build (docs/BENCHMARKS.md).

use gemm_common::simd::{MixedSimd, V3};
use gemm_f32::microkernel::fma::f32 as avx2;

use super::{gemm_call, GemmArgs, GemmCall};

/// Whether `gemm` runs its AVX-512 code on this CPU (it checks AVX-512F alone, then uses
/// AVX-512F instructions only).
pub fn gemm_takes_avx512() -> bool {
    std::is_x86_feature_detected!("avx512f")
}

/// `gemm::gemm` as `super::gemm_blocks` calls it (alpha = beta = 1, no conjugation, one
/// thread), with `gemm`'s AVX2 code for the calls whose sums would follow the vector width.
///
/// # Safety
/// As [`GemmCall`]'s: every index read or written inside the buffers, dst aliasing neither
/// operand.
pub(super) unsafe fn product(c: GemmArgs) {
    let call: GemmCall = if gemm_takes_avx512() && width_dependent(&c) {
        on_avx2
    } else {
        gemm_call
    };
    call(c)
}

/// The same call on `gemm`'s AVX2 code whatever the CPU has: what the AVX2 build computes
/// (`tests/matmul.rs` compares [`product`] with it on every shape of the nets' passes). On a
/// CPU without AVX2 and FMA, `gemm` itself (its scalar code there, in either build).
///
/// # Safety
/// As [`product`]'s.
pub(super) unsafe fn on_avx2(c: GemmArgs) {
    let Some(simd) = <V3 as MixedSimd<f32, f32, f32, f32>>::try_new() else {
        return gemm_call(c);
    };
    let GemmArgs {
        mnk: (m, n, k),
        dst,
        dst_strides: (dst_cs, dst_rs),
        read_dst,
        lhs,
        lhs_strides: (lhs_cs, lhs_rs),
        rhs,
        rhs_strides: (rhs_cs, rhs_rs),
    } = c.as_gemm_sees_it();
    // What `gemm_f32`'s AVX2 entry point (`fma::gemm_basic`) runs: 8 lanes, its microkernel
    // and horizontal-kernel tables, a plain multiply-add for its scalar fallbacks.
    const N: usize = 8;
    gemm_common::gemm::gemm_basic_generic::<
        _,
        f32,
        N,
        { avx2::MR_DIV_N * N },
        { avx2::NR },
        { avx2::MR_DIV_N },
        { avx2::H_M },
        { avx2::H_N },
    >(
        simd,
        m,
        n,
        k,
        dst,
        dst_cs,
        dst_rs,
        read_dst,
        lhs,
        lhs_cs,
        lhs_rs,
        rhs,
        rhs_cs,
        rhs_rs,
        1.0,
        1.0,
        false,
        false,
        false,
        |a, b, c| a * b + c,
        &avx2::UKR,
        &avx2::H_UKR,
        false,
        gemm::Parallelism::None,
    );
}

/// Whether `gemm_common::gemm::gemm_basic_generic` would compute this call (after
/// `gemm::gemm`'s transpose) in code whose sums follow the vector width: its horizontal kernel
/// (at most 256 outputs, both operands contiguous along the inner index) or its row-major
/// matrix-vector product (one column or row, reduced across lanes). Its other paths give the
/// same bits at either width: the packed microkernel (one fused chain per output, in order),
/// the column-major matrix-vector product (fused chains per output, by the vector or by the
/// scalar fallback alike) and the inner index of 2 or less (scalar code). Its checks, in its
/// order.
fn width_dependent(c: &GemmArgs) -> bool {
    let c = c.as_gemm_sees_it();
    let ((m, n, k), (dst_cs, dst_rs)) = (c.mnk, c.dst_strides);
    let ((lhs_cs, lhs_rs), (rhs_cs, rhs_rs)) = (c.lhs_strides, c.rhs_strides);
    if m == 0 || n == 0 || k == 0 {
        return false;
    }
    if lhs_cs == 1 && rhs_rs == 1 && m * n <= 16 * 16 {
        return true; // the horizontal kernel
    }
    if k <= 2 {
        return false; // `gevv`
    }
    if n <= 1 && lhs_rs == 1 && dst_rs == 1 {
        return false; // column-major matrix-vector product
    }
    if n <= 1 && lhs_cs == 1 && rhs_rs == 1 {
        return true; // row-major matrix-vector product
    }
    if m <= 1 && rhs_cs == 1 && dst_cs == 1 {
        return false; // the same, transposed
    }
    m <= 1 && rhs_rs == 1 && lhs_cs == 1
}
