//! The matrix product of the hand-written MLP passes ([`crate::learn::fastmlp`]): natively the
//! `gemm` crate's kernels (AVX2/FMA by run-time choice), in wasm our own SIMD128 kernel.
//!
//! **The ordered product.** [`ordered`] defines one result for `A B`: every output is
//! `((0 + a_0 b_0) + a_1 b_1) + ...`, the products in the order of the inner index, each
//! multiply and each add rounded (no fused multiply-add: WebAssembly's SIMD128 has none). The
//! wasm kernel computes exactly that with four lanes at a time, so its result does not depend on
//! the blocking, the tails or the machine: a seed gives the same run in every browser. `gemm`
//! fuses and blocks the inner index by the cache, so natively the two agree to rounding, not to
//! the bit (`tests/matmul.rs`), and the native build keeps `gemm`: its AVX2 FMA kernel is twice
//! what an unfused product can reach, and every committed native run was made with it.
//!
//! ```
//! use maddpg_e::matmul::{ordered, Operand};
//! // [1 2; 3 4] [5; 6] = [17; 39]
//! let a = [1.0f32, 2.0, 3.0, 4.0];
//! let b = [5.0f32, 6.0];
//! let mut c = [0.0f32; 2];
//! ordered((2, 1, 2), &mut c, Operand::rows(&a, 2), Operand::rows(&b, 1), &mut Vec::new());
//! assert_eq!(c, [17.0, 39.0]);
//! ```

/// A matrix inside a slice: element (r, c) at `data[r * rs + c * cs]`.
#[derive(Clone, Copy, Debug)]
pub struct Operand<'a> {
    pub data: &'a [f32],
    pub rs: usize,
    pub cs: usize,
}

impl<'a> Operand<'a> {
    /// Row-major rows of `stride` floats.
    pub fn rows(data: &'a [f32], stride: usize) -> Operand<'a> {
        Operand {
            data,
            rs: stride,
            cs: 1,
        }
    }

    /// The transpose, without copying.
    pub fn t(self) -> Operand<'a> {
        Operand {
            data: self.data,
            rs: self.cs,
            cs: self.rs,
        }
    }

    fn fits(&self, rows: usize, cols: usize) -> bool {
        rows == 0 || cols == 0 || self.data.len() > (rows - 1) * self.rs + (cols - 1) * self.cs
    }

    fn at(&self, r: usize, c: usize) -> f32 {
        self.data[r * self.rs + c * self.cs]
    }
}

/// `dst (m x n, row-major) = A (m x k) B (k x n)` by the build's kernel: `gemm` natively,
/// [`ordered`] in wasm. `pack` is a buffer the wasm kernel may reuse.
pub fn product(
    (m, n, k): (usize, usize, usize),
    dst: &mut [f32],
    a: Operand,
    b: Operand,
    pack: &mut Vec<f32>,
) {
    check((m, n, k), dst, &a, &b);
    if cfg!(target_arch = "wasm32") {
        ordered((m, n, k), dst, a, b, pack);
    } else {
        gemm_product((m, n, k), dst, a, b);
    }
}

fn check((m, n, k): (usize, usize, usize), dst: &[f32], a: &Operand, b: &Operand) {
    assert!(dst.len() >= m * n, "matmul: destination too small");
    assert!(a.fits(m, k), "matmul: lhs too small");
    assert!(b.fits(k, n), "matmul: rhs too small");
}

/// One single-threaded call of the `gemm` kernels.
fn gemm_product((m, n, k): (usize, usize, usize), dst: &mut [f32], a: Operand, b: Operand) {
    if m == 0 || n == 0 {
        return;
    }
    // SAFETY: `check` keeps every index gemm reads or writes inside the slices, and dst does
    // not alias a or b (it is a unique borrow).
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            dst.as_mut_ptr(),
            1,
            n as isize,
            false,
            a.data.as_ptr(),
            a.cs as isize,
            a.rs as isize,
            b.data.as_ptr(),
            b.cs as isize,
            b.rs as isize,
            1.0,
            1.0,
            false,
            false,
            false,
            gemm::Parallelism::None,
        );
    }
}

/// The ordered product (see the module's docs): SIMD128 in wasm, the plain loop elsewhere; both
/// give the same bits. `pack` holds B's rows when they are not contiguous.
pub fn ordered(
    (m, n, k): (usize, usize, usize),
    dst: &mut [f32],
    a: Operand,
    b: Operand,
    pack: &mut Vec<f32>,
) {
    check((m, n, k), dst, &a, &b);
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        dst[..m * n].fill(0.0);
        return;
    }
    if n < 4 && m >= 4 && a.rs == 1 {
        // A narrow output whose A^T has contiguous rows (a weight gradient of the output
        // layer, A = X^T): compute dst^T = B^T A^T, four of its columns at a time, then
        // transpose. The same products in the same order, so the same bits.
        let mut t = std::mem::take(pack);
        t.clear();
        t.resize(n * m, 0.0);
        ordered((n, m, k), &mut t, b.t(), a.t(), &mut Vec::new());
        for i in 0..m {
            for j in 0..n {
                dst[i * n + j] = t[j * m + i];
            }
        }
        *pack = t;
        return;
    }
    #[cfg(target_arch = "wasm32")]
    {
        let b = if b.cs == 1 {
            b
        } else {
            // Rows of B contiguous for the vector loads (B = W^T in a backward pass: a
            // 64 x 64 copy against a 1024 x 64 x 64 product).
            pack.clear();
            pack.extend((0..k).flat_map(|p| (0..n).map(move |j| b.at(p, j))));
            Operand::rows(pack, n)
        };
        // A long inner index (a weight gradient sums over the batch) in slices of KC, so that
        // the slices of A and B a pass over dst reads stay in the first-level cache; each
        // output carries its partial sum from one slice to the next, so the order is kept.
        const KC: usize = 64;
        let mut p0 = 0;
        while p0 < k {
            let p1 = if k - p0 > KC + KC / 2 { p0 + KC } else { k };
            let a_p = Operand {
                data: &a.data[p0 * a.cs..],
                ..a
            };
            let b_p = Operand {
                data: &b.data[p0 * b.rs..],
                ..b
            };
            simd::product((m, n, p1 - p0), dst, a_p, b_p, p0 > 0);
            p0 = p1;
        }
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = pack;
        plain((m, n, k), dst, a, b);
    }
}

/// The definition: every output summed over the inner index in order, unfused.
pub fn plain((m, n, k): (usize, usize, usize), dst: &mut [f32], a: Operand, b: Operand) {
    for i in 0..m {
        for j in 0..n {
            let mut acc = 0.0f32;
            for p in 0..k {
                acc += a.at(i, p) * b.at(p, j);
            }
            dst[i * n + j] = acc;
        }
    }
}

#[cfg(target_arch = "wasm32")]
mod simd {
    use super::Operand;
    use core::arch::wasm32::*;

    /// Rows of A a block: with two vectors of B a step, 4 x 2 accumulators, 2 loads of B and
    /// one broadcast hold 11 of the 16 vector registers V8 has on x86-64.
    const MR: usize = 4;

    /// `dst = A B` with B's rows contiguous (`b.cs == 1`); with `carry`, `dst += A B`, each
    /// output's sum going on from the value in dst.
    #[inline(never)]
    pub fn product(
        (m, n, k): (usize, usize, usize),
        dst: &mut [f32],
        a: Operand,
        b: Operand,
        carry: bool,
    ) {
        debug_assert_eq!(b.cs, 1);
        let mut i = 0;
        if n < 4 {
            // Too narrow for vectors along a row (the output layers' forward pass): vectors
            // down the columns instead, eight rows at a time.
            while i + 8 <= m {
                narrow::<2>(i, (n, k), dst, a, b, carry);
                i += 8;
            }
            if i + 4 <= m {
                narrow::<1>(i, (n, k), dst, a, b, carry);
                i += 4;
            }
        }
        while i < m {
            let rows = (m - i).min(MR);
            match rows {
                4 => band::<4>(i, (n, k), dst, a, b, carry),
                3 => band::<3>(i, (n, k), dst, a, b, carry),
                2 => band::<2>(i, (n, k), dst, a, b, carry),
                _ => band::<1>(i, (n, k), dst, a, b, carry),
            }
            i += rows;
        }
    }

    /// Rows `i..i + R` of dst: eight columns a block, then four, then one at a time.
    fn band<const R: usize>(
        i: usize,
        (n, k): (usize, usize),
        dst: &mut [f32],
        a: Operand,
        b: Operand,
        carry: bool,
    ) {
        let mut j = 0;
        while j + 8 <= n {
            block::<R, 2>(i, j, (n, k), dst, a, b, carry);
            j += 8;
        }
        if j + 4 <= n {
            block::<R, 1>(i, j, (n, k), dst, a, b, carry);
            j += 4;
        }
        for jj in j..n {
            column::<R>(i, jj, (n, k), dst, a, b, carry);
        }
    }

    /// Rows `i..i + 4V` of a dst of at most 3 columns: lane l of vector v holds row
    /// i + 4v + l, gathered from A's column p; a lane adds its products in the order of p.
    fn narrow<const V: usize>(
        i: usize,
        (n, k): (usize, usize),
        dst: &mut [f32],
        a: Operand,
        b: Operand,
        carry: bool,
    ) {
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
                    *s = f32x4_add(*s, f32x4_mul(*x, bv));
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
    #[allow(clippy::too_many_arguments)]
    fn column<const R: usize>(
        i: usize,
        j: usize,
        (n, k): (usize, usize),
        dst: &mut [f32],
        a: Operand,
        b: Operand,
        carry: bool,
    ) {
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
    #[allow(clippy::too_many_arguments)]
    fn block<const R: usize, const V: usize>(
        i: usize,
        j: usize,
        (n, k): (usize, usize),
        dst: &mut [f32],
        a: Operand,
        b: Operand,
        carry: bool,
    ) {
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
                    *s = f32x4_add(*s, f32x4_mul(av, *y));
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
}
