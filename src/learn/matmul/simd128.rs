//! The wasm kernel of the ordered product ([`super::ordered`]): WebAssembly SIMD (128 bits,
//! four lanes, no fused multiply-add), register blocks of 4 rows x 8 columns. With `RELAXED`
//! (only in a build with the `relaxed-simd` target feature, the opt-in relaxed package) the same
//! blocks use the relaxed multiply-add, which the engine fuses where the CPU has FMA: the same
//! order of the products, but rounded once or twice per step depending on the machine.

use super::Operand;
use core::arch::wasm32::*;

/// Rows of A a block: with two vectors of B a step, 4 x 2 accumulators, 2 loads of B and
/// one broadcast hold 11 of the 16 vector registers V8 has on x86-64.
const MR: usize = 4;

/// `s + x y`: the multiply and the add each rounded, or with `RELAXED` WebAssembly's relaxed
/// multiply-add (fused on a CPU with FMA, as V8 lowers it there, else the same two roundings).
/// The peak microbenchmark (`experiments::roofline`) times this same step.
#[inline(always)]
pub(crate) fn madd<const RELAXED: bool>(x: v128, y: v128, s: v128) -> v128 {
    #[cfg(target_feature = "relaxed-simd")]
    if RELAXED {
        return f32x4_relaxed_madd(x, y, s);
    }
    f32x4_add(s, f32x4_mul(x, y))
}

/// What every part of one product shares: dst's width, the inner index's length, the operands
/// and whether dst's values are carried on.
#[derive(Clone, Copy)]
struct Job<'a> {
    n: usize,
    k: usize,
    a: Operand<'a>,
    b: Operand<'a>,
    carry: bool,
}

/// `dst = A B` with B's rows contiguous (`b.cs == 1`); with `carry`, `dst += A B`, each
/// output's sum going on from the value in dst.
#[inline(never)]
pub fn product<const RELAXED: bool>(
    (m, n, k): (usize, usize, usize),
    dst: &mut [f32],
    a: Operand,
    b: Operand,
    carry: bool,
) {
    debug_assert_eq!(b.cs, 1);
    let job = Job { n, k, a, b, carry };
    let mut i = 0;
    if n < 4 {
        // Too narrow for vectors along a row (the output layers' forward pass): vectors
        // down the columns instead, eight rows at a time.
        while i + 8 <= m {
            narrow::<2, RELAXED>(job, i, dst);
            i += 8;
        }
        if i + 4 <= m {
            narrow::<1, RELAXED>(job, i, dst);
            i += 4;
        }
    }
    while i < m {
        let rows = (m - i).min(MR);
        match rows {
            4 => band::<4, RELAXED>(job, i, dst),
            3 => band::<3, RELAXED>(job, i, dst),
            2 => band::<2, RELAXED>(job, i, dst),
            _ => band::<1, RELAXED>(job, i, dst),
        }
        i += rows;
    }
}

/// Rows `i..i + R` of dst: eight columns a block, then four, then one at a time.
fn band<const R: usize, const RELAXED: bool>(job: Job, i: usize, dst: &mut [f32]) {
    let n = job.n;
    let mut j = 0;
    while j + 8 <= n {
        block::<R, 2, RELAXED>(job, i, j, dst);
        j += 8;
    }
    if j + 4 <= n {
        block::<R, 1, RELAXED>(job, i, j, dst);
        j += 4;
    }
    for jj in j..n {
        column::<R>(job, i, jj, dst);
    }
}

/// Rows `i..i + 4V` of a dst of at most 3 columns: lane l of vector v holds row
/// i + 4v + l, gathered from A's column p; a lane adds its products in the order of p.
fn narrow<const V: usize, const RELAXED: bool>(job: Job, i: usize, dst: &mut [f32]) {
    let Job { n, k, a, b, carry } = job;
    assert!(n < 4 && (i + 4 * V) * n <= dst.len());
    let mut acc = [[f32x4_splat(0.0); V]; 3];
    if carry {
        for (j, col) in acc.iter_mut().enumerate().take(n) {
            for (v, s) in col.iter_mut().enumerate() {
                let at = |l: usize| dst[(i + 4 * v + l) * n + j];
                *s = f32x4(at(0), at(1), at(2), at(3));
            }
        }
    }
    // Row i + 4v + l of A at column p.
    let mut ap = [[a.data.as_ptr(); 4]; V];
    for (v, rows) in ap.iter_mut().enumerate() {
        for (l, x) in rows.iter_mut().enumerate() {
            // SAFETY: (i + 4v + l, 0) lies inside A.
            *x = unsafe { x.add((i + 4 * v + l) * a.rs) };
        }
    }
    let mut bp = b.data.as_ptr();
    for _ in 0..k {
        let mut av = [f32x4_splat(0.0); V];
        for (x, rows) in av.iter_mut().zip(ap.iter_mut()) {
            // SAFETY: each pointer is at (row, p) inside A.
            unsafe {
                *x = f32x4(*rows[0], *rows[1], *rows[2], *rows[3]);
            }
            for y in rows.iter_mut() {
                *y = y.wrapping_add(a.cs);
            }
        }
        for (j, col) in acc.iter_mut().enumerate().take(n) {
            // SAFETY: (p, j) lies inside B.
            let bv = f32x4_splat(unsafe { *bp.add(j) });
            for (s, x) in col.iter_mut().zip(&av) {
                *s = madd::<RELAXED>(*x, bv, *s);
            }
        }
        bp = bp.wrapping_add(b.rs);
    }
    for (j, col) in acc.iter().enumerate().take(n) {
        for (v, s) in col.iter().enumerate() {
            let lanes = [
                f32x4_extract_lane::<0>(*s),
                f32x4_extract_lane::<1>(*s),
                f32x4_extract_lane::<2>(*s),
                f32x4_extract_lane::<3>(*s),
            ];
            for (l, x) in lanes.into_iter().enumerate() {
                dst[(i + 4 * v + l) * n + j] = x;
            }
        }
    }
}

/// Rows `i..i + R` of column `j` of dst, one product at a time in the order of p.
#[inline(never)]
fn column<const R: usize>(job: Job, i: usize, j: usize, dst: &mut [f32]) {
    let Job { n, k, a, b, carry } = job;
    for r in 0..R {
        let mut acc = if carry { dst[(i + r) * n + j] } else { 0.0 };
        for p in 0..k {
            acc += a.at(i + r, p) * b.at(p, j);
        }
        dst[(i + r) * n + j] = acc;
    }
}

/// Rows `i..i + R`, columns `j..j + 4V` of dst, accumulated over the whole inner index in
/// registers: a lane adds its products in the order of p, as [`super::plain`] does.
#[inline(always)]
fn block<const R: usize, const V: usize, const RELAXED: bool>(
    job: Job,
    i: usize,
    j: usize,
    dst: &mut [f32],
) {
    let Job { n, k, a, b, carry } = job;
    // The bounds were checked once for the whole product (`super::check`); within it
    // every index below is in range.
    assert!(i + R <= dst.len() / n.max(1) && j + 4 * V <= n);
    let mut acc = [[f32x4_splat(0.0); V]; R];
    if carry {
        for (r, row) in acc.iter_mut().enumerate() {
            for (v, s) in row.iter_mut().enumerate() {
                let at = (i + r) * n + j + 4 * v;
                // SAFETY: inside dst (asserted above); unaligned loads are allowed.
                *s = unsafe { v128_load(dst[at..at + 4].as_ptr() as *const v128) };
            }
        }
    }
    // Pointers stepped along p: row r of A at column p, row p of B at column j.
    let mut ap = [a.data.as_ptr(); R];
    for (r, x) in ap.iter_mut().enumerate() {
        // SAFETY: (i + r, 0) lies inside A.
        *x = unsafe { x.add((i + r) * a.rs) };
    }
    // SAFETY: (0, j) lies inside B.
    let mut bp = unsafe { b.data.as_ptr().add(j) };
    for _ in 0..k {
        let mut bv = [f32x4_splat(0.0); V];
        for (v, x) in bv.iter_mut().enumerate() {
            // SAFETY: (p, j + 4v .. j + 4v + 4) lies inside B (checked above).
            *x = unsafe { v128_load(bp.add(4 * v) as *const v128) };
        }
        for (row, x) in acc.iter_mut().zip(ap.iter_mut()) {
            // SAFETY: (i + r, p) lies inside A.
            let av = f32x4_splat(unsafe { **x });
            for (s, y) in row.iter_mut().zip(&bv) {
                *s = madd::<RELAXED>(av, *y, *s);
            }
            *x = x.wrapping_add(a.cs);
        }
        bp = bp.wrapping_add(b.rs);
    }
    for (r, row) in acc.iter().enumerate() {
        for (v, s) in row.iter().enumerate() {
            let at = (i + r) * n + j + 4 * v;
            // SAFETY: inside dst (asserted above); unaligned stores are allowed.
            unsafe { v128_store(dst[at..at + 4].as_mut_ptr() as *mut v128, *s) };
        }
    }
}
