//! The native kernel of the build's product ([`super::product`]) on cores with AVX2 and FMA:
//! register blocks of 6 rows x 16 columns (12 accumulators, 2 loads of B and a broadcast of A a
//! step: 15 of the 16 vector registers), reading A and B where they are, so nothing is packed.
//!
//! Its arithmetic is that of `gemm`'s microkernel, which made every committed native run: each
//! output's accumulator starts at +0 and takes one fused multiply-add per product in the order
//! of the inner index, and a block of the inner index after the first is added to dst once. So
//! it gives `gemm`'s bits (`tests/matmul.rs`), where `gemm` would run that microkernel: the
//! caller sends it only shapes `gemm` does not route to its matrix-vector or dot-product code.

use super::Operand;
use std::arch::x86_64::*;

/// Rows of A a block.
const MR: usize = 6;

/// Whether this core has the instructions (the standard library caches the answer).
pub fn available() -> bool {
    is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
}

/// `dst = A B`, or with `carry` `dst = dst + A B` (the block's sum added once), with B's rows
/// contiguous (`b.cs == 1`).
///
/// # Safety
/// The core must have AVX2 and FMA ([`available`]); the operands must hold the product's
/// elements (`super::check`) and `b.cs` must be 1.
#[target_feature(enable = "avx2,fma")]
pub unsafe fn product(
    (m, n, k): (usize, usize, usize),
    dst: &mut [f32],
    a: Operand,
    b: Operand,
    carry: bool,
) {
    debug_assert_eq!(b.cs, 1);
    let mut i = 0;
    while i < m {
        let rows = (m - i).min(MR);
        // SAFETY (each): as the caller's; rows i..i + rows lie inside A and dst.
        unsafe {
            match rows {
                6 => band::<6>(i, (n, k), dst, a, b, carry),
                5 => band::<5>(i, (n, k), dst, a, b, carry),
                4 => band::<4>(i, (n, k), dst, a, b, carry),
                3 => band::<3>(i, (n, k), dst, a, b, carry),
                2 => band::<2>(i, (n, k), dst, a, b, carry),
                _ => band::<1>(i, (n, k), dst, a, b, carry),
            }
        }
        i += rows;
    }
}

/// Rows `i..i + R` of dst: sixteen columns a block, then eight, then one at a time.
#[target_feature(enable = "avx2,fma")]
unsafe fn band<const R: usize>(
    i: usize,
    (n, k): (usize, usize),
    dst: &mut [f32],
    a: Operand,
    b: Operand,
    carry: bool,
) {
    let mut j = 0;
    while j + 16 <= n {
        // SAFETY: columns j..j + 16 lie inside B and dst.
        unsafe { block::<R, 2>(i, j, (n, k), dst, a, b, carry) };
        j += 16;
    }
    while j + 8 <= n {
        // SAFETY: as above, for 8 columns.
        unsafe { block::<R, 1>(i, j, (n, k), dst, a, b, carry) };
        j += 8;
    }
    for jj in j..n {
        for r in 0..R {
            let mut acc = 0.0f32;
            for p in 0..k {
                acc = a.at(i + r, p).mul_add(b.at(p, jj), acc);
            }
            let d = &mut dst[(i + r) * n + jj];
            *d = if carry { *d + acc } else { acc };
        }
    }
}

/// Rows `i..i + R`, columns `j..j + 8V` of dst, accumulated over the inner index in registers.
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
#[inline]
unsafe fn block<const R: usize, const V: usize>(
    i: usize,
    j: usize,
    (n, k): (usize, usize),
    dst: &mut [f32],
    a: Operand,
    b: Operand,
    carry: bool,
) {
    assert!((i + R) * n <= dst.len() && j + 8 * V <= n);
    let mut acc = [[_mm256_setzero_ps(); V]; R];
    // Pointers stepped along p: row r of A at column p, row p of B at column j.
    let mut ap = [a.data.as_ptr(); R];
    for (r, x) in ap.iter_mut().enumerate() {
        *x = x.wrapping_add((i + r) * a.rs);
    }
    let mut bp = b.data.as_ptr().wrapping_add(j);
    for _ in 0..k {
        let mut bv = [_mm256_setzero_ps(); V];
        for (v, x) in bv.iter_mut().enumerate() {
            // SAFETY: (p, j + 8v .. j + 8v + 8) lies inside B (the caller's bounds).
            *x = unsafe { _mm256_loadu_ps(bp.add(8 * v)) };
        }
        for (row, x) in acc.iter_mut().zip(ap.iter_mut()) {
            // SAFETY: (i + r, p) lies inside A.
            let av = _mm256_set1_ps(unsafe { **x });
            for (s, y) in row.iter_mut().zip(&bv) {
                *s = _mm256_fmadd_ps(av, *y, *s);
            }
            *x = x.wrapping_add(a.cs);
        }
        bp = bp.wrapping_add(b.rs);
    }
    for (r, row) in acc.iter().enumerate() {
        for (v, s) in row.iter().enumerate() {
            let at = (i + r) * n + j + 8 * v;
            let d = dst[at..at + 8].as_mut_ptr();
            // SAFETY: inside dst (asserted above); unaligned loads and stores are allowed.
            unsafe {
                let out = if carry {
                    _mm256_add_ps(_mm256_loadu_ps(d), *s)
                } else {
                    *s
                };
                _mm256_storeu_ps(d, out);
            }
        }
    }
}
