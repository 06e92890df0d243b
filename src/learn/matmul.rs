//! The matrix product of the hand-written MLP passes ([`crate::learn::fastmlp`]): natively the
//! `gemm` crate's kernels (AVX-512 or AVX2/FMA by run-time choice), in wasm our own SIMD128 kernel.
//!
//! **The ordered product.** [`ordered`] defines one result for `A B`: every output is
//! `((0 + a_0 b_0) + a_1 b_1) + ...`, the products in the order of the inner index, each
//! multiply and each add rounded (no fused multiply-add: WebAssembly's SIMD128 has none). The
//! wasm kernel computes exactly that with four lanes at a time, so its result does not depend on
//! the blocking, the tails or the machine: a seed gives the same run in every browser. `gemm`
//! fuses, so natively the two agree to rounding, not to the bit (`tests/matmul.rs`), and the
//! native build keeps `gemm`: its AVX2 FMA kernel is twice what an unfused product can reach,
//! and every committed native run was made with it. Its blocks of the inner index are fixed
//! here ([`GEMM_KC`]), so that they do not follow the machine's cache.
//!
//! **AVX-512** (native, the `avx512` feature, on by default; off with `--no-default-features`):
//! on a CPU with AVX-512F `gemm` takes its AVX-512 kernels, 1.3-1.6x the update round
//! (docs/BENCHMARKS.md). Its packed microkernel sums each output in the same fused chain as the
//! AVX2 one; its narrow paths (one row or column, a few outputs) keep a partial sum per lane
//! and would sum 16 lanes instead of 8, so those calls run on `gemm`'s AVX2 code
//! (`matmul/avx2_order.rs`): the build gives the AVX2 build's bits on every machine
//! (`tests/matmul.rs`; the committed runs replay byte for byte in it).
//!
//! **The relaxed build** (opt-in, `make pkg-relaxed`: wasm with `+relaxed-simd`) runs the same
//! kernel with WebAssembly's relaxed multiply-add, which V8 fuses on a CPU with FMA: 1.1-1.35x
//! the default package's update round (docs/BENCHMARKS.md), but rounded once per step where the CPU
//! fuses and twice where it does not, so a seed's run depends on the machine. The default
//! package, the page's, keeps the ordered product.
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
        kernel::<RELAXED>((m, n, k), dst, a, b, pack);
        return;
    }
    gemm_product((m, n, k), dst, a, b);
}

/// Whether this is the relaxed build (wasm with the `relaxed-simd` target feature, `make
/// pkg-relaxed`): its [`product`] uses WebAssembly's relaxed multiply-add, fused where the CPU
/// has FMA, so its runs are not the same bits on every machine (nor those of the default wasm
/// build). [`ordered`] keeps its definition in every build.
pub const RELAXED: bool = cfg!(target_feature = "relaxed-simd");

/// The build's product kernel by name: `gemm` natively (`gemm-avx512` with the `avx512`
/// feature on a CPU where `gemm` picks its AVX-512 kernels), `simd128` in wasm,
/// `simd128-relaxed` in the relaxed build (`bench --json` reports it).
pub fn kernel_name() -> &'static str {
    #[cfg(all(feature = "avx512", target_arch = "x86_64"))]
    if avx2_order::gemm_takes_avx512() {
        return "gemm-avx512";
    }
    match (cfg!(target_arch = "wasm32"), RELAXED) {
        (false, _) => "gemm",
        (true, false) => "simd128",
        (true, true) => "simd128-relaxed",
    }
}

/// B itself if its rows are contiguous, else a copy in `pack` that is (B = W^T in a backward
/// pass: a 64 x 64 copy against a 1024 x 64 x 64 product).
#[cfg(target_arch = "wasm32")]
fn contiguous_rows<'a>(
    b: Operand<'a>,
    (k, n): (usize, usize),
    pack: &'a mut Vec<f32>,
) -> Operand<'a> {
    if b.cs == 1 {
        return b;
    }
    // Row by row into a buffer of the final size: an `extend` over a flat_map pushed one
    // element at a time, 4-11 % of a batch-256 round in wasm (`node --cpu-prof`).
    pack.clear();
    pack.resize(k * n, 0.0);
    for (p, row) in pack.chunks_exact_mut(n.max(1)).enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = b.at(p, j);
        }
    }
    Operand::rows(pack, n)
}

fn check((m, n, k): (usize, usize, usize), dst: &[f32], a: &Operand, b: &Operand) {
    assert!(dst.len() >= m * n, "matmul: destination too small");
    assert!(a.fits(m, k), "matmul: lhs too small");
    assert!(b.fits(k, n), "matmul: rhs too small");
}

/// The longest inner index one `gemm` call is given. `gemm` cuts a longer one into blocks and
/// adds each block's sum to the last, so the blocks decide the last bits: 512 long for products
/// up to 64 x 64 (every product of the default nets: a weight gradient at batch 1024 sums two
/// blocks of 512), but for wider nets a length derived from the first-level cache (at least
/// 512; 1024 on a 48 KiB, 12-way L1). Cutting here at 512 gives every machine the same blocks,
/// and the default nets the bits they always had.
pub const GEMM_KC: usize = 512;

/// Single-threaded calls of the `gemm` kernels, one per block of [`GEMM_KC`] of the inner index.
fn gemm_product((m, n, k): (usize, usize, usize), dst: &mut [f32], a: Operand, b: Operand) {
    #[cfg(all(feature = "avx512", target_arch = "x86_64"))]
    gemm_blocks((m, n, k), dst, a, b, avx2_order::product);
    #[cfg(not(all(feature = "avx512", target_arch = "x86_64")))]
    gemm_blocks((m, n, k), dst, a, b, gemm_call);
}

/// [`product`] of the AVX-512 build on `gemm`'s AVX2 code alone, whatever the CPU: the AVX2
/// build's result, which the AVX-512 build must give to the bit (`matmul/avx2_order.rs`).
#[cfg(all(feature = "avx512", target_arch = "x86_64"))]
pub fn avx2_product((m, n, k): (usize, usize, usize), dst: &mut [f32], a: Operand, b: Operand) {
    check((m, n, k), dst, &a, &b);
    gemm_blocks((m, n, k), dst, a, b, avx2_order::on_avx2);
}

/// One call of `gemm`, in its own terms: `dst (m x n) = A (m x k) B (k x n)`, each matrix by
/// a pointer and its (column, row) strides, plus whether dst is added to (`read_dst`).
#[derive(Clone, Copy)]
struct GemmArgs {
    mnk: (usize, usize, usize),
    dst: *mut f32,
    dst_strides: (isize, isize),
    read_dst: bool,
    lhs: *const f32,
    lhs_strides: (isize, isize),
    rhs: *const f32,
    rhs_strides: (isize, isize),
}

#[cfg(all(feature = "avx512", target_arch = "x86_64"))]
impl GemmArgs {
    /// The same call as `gemm::gemm` sees it after its first step: a destination with
    /// contiguous columns is computed as its transpose, dst^T = B^T A^T (our strides are never
    /// negative, its second step).
    fn as_gemm_sees_it(self) -> GemmArgs {
        let (m, n, _) = self.mnk;
        let (dst_cs, dst_rs) = self.dst_strides;
        if dst_cs >= dst_rs {
            return self;
        }
        let flip = |(cs, rs): (isize, isize)| (rs, cs);
        GemmArgs {
            mnk: (n, m, self.mnk.2),
            dst_strides: (dst_rs, dst_cs),
            lhs: self.rhs,
            lhs_strides: flip(self.rhs_strides),
            rhs: self.lhs,
            rhs_strides: flip(self.lhs_strides),
            ..self
        }
    }
}

/// A kernel that computes a [`GemmArgs`].
///
/// # Safety
/// `gemm::gemm`'s: every index read or written inside the buffers, dst aliasing neither operand.
type GemmCall = unsafe fn(GemmArgs);

/// `gemm::gemm` with alpha = beta = 1 (dst = dst + A B where it reads dst), no conjugation,
/// one thread.
///
/// # Safety
/// As [`GemmCall`]'s.
unsafe fn gemm_call(c: GemmArgs) {
    let GemmArgs {
        mnk: (m, n, k),
        dst_strides: (dst_cs, dst_rs),
        lhs_strides: (lhs_cs, lhs_rs),
        rhs_strides: (rhs_cs, rhs_rs),
        ..
    } = c;
    gemm::gemm(
        m,
        n,
        k,
        c.dst,
        dst_cs,
        dst_rs,
        c.read_dst,
        c.lhs,
        lhs_cs,
        lhs_rs,
        c.rhs,
        rhs_cs,
        rhs_rs,
        1.0,
        1.0,
        false,
        false,
        false,
        gemm::Parallelism::None,
    );
}

/// The product as calls of `call`, one per block of [`GEMM_KC`] of the inner index.
fn gemm_blocks(
    (m, n, k): (usize, usize, usize),
    dst: &mut [f32],
    a: Operand,
    b: Operand,
    call: GemmCall,
) {
    if m == 0 || n == 0 {
        return;
    }
    let mut p0 = 0;
    loop {
        let kb = (k - p0).min(GEMM_KC);
        // SAFETY: `check` keeps every index gemm reads or writes inside the slices (block p0 of
        // A's columns and B's rows lies inside them), and dst does not alias a or b (it is a
        // unique borrow).
        unsafe {
            call(GemmArgs {
                mnk: (m, n, kb),
                dst: dst.as_mut_ptr(),
                dst_strides: (1, n as isize),
                // After the first block: dst = 1 dst + 1 (this block's sum), as gemm adds its
                // own blocks.
                read_dst: p0 > 0,
                lhs: a.data.as_ptr().add(p0 * a.cs),
                lhs_strides: (a.cs as isize, a.rs as isize),
                rhs: b.data.as_ptr().add(p0 * b.rs),
                rhs_strides: (b.cs as isize, b.rs as isize),
            });
        }
        p0 += kb;
        if p0 >= k {
            break;
        }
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
    kernel::<false>((m, n, k), dst, a, b, pack);
}

/// [`ordered`] without the checks, or with `RELAXED` (the relaxed build) the same blocks and
/// order with the relaxed multiply-add.
fn kernel<const RELAXED: bool>(
    (m, n, k): (usize, usize, usize),
    dst: &mut [f32],
    a: Operand,
    b: Operand,
    pack: &mut Vec<f32>,
) {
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
        kernel::<RELAXED>((n, m, k), &mut t, b.t(), a.t(), &mut Vec::new());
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
        let b = contiguous_rows(b, (k, n), pack);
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
            simd128::product::<RELAXED>((m, n, p1 - p0), dst, a_p, b_p, p0 > 0);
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
pub(crate) mod simd128;

#[cfg(all(feature = "avx512", target_arch = "x86_64"))]
mod avx2_order;
