//! The matrix product of the hand-written passes: the ordered kernel (SIMD128 under
//! `wasm-pack test --node`, the plain loop natively) gives the bits of its definition on every
//! shape the update round uses and on every tail, each build's product agrees with the plain
//! loop to rounding (natively that is `gemm`'s fused kernel), and natively the inner index goes
//! to `gemm` in fixed blocks.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use maddpg_e::matmul::{ordered, plain, product, Operand};
use maddpg_e::rng::Rng;

/// Whether two results are the same floats to the bit.
fn same_bits(got: &[f32], want: &[f32]) -> bool {
    got.len() == want.len()
        && got
            .iter()
            .zip(want)
            .all(|(g, w)| g.to_bits() == w.to_bits())
}

fn random(len: usize, seed: u64) -> Vec<f32> {
    let mut v = vec![0f32; len];
    Rng::new(seed).fill_uniform(&mut v, 1.0);
    v
}

/// What [`each_product`] hands each product: its name, (m, n, k), A and B.
type Check<'a> = dyn FnMut(&str, (usize, usize, usize), Operand, Operand) + 'a;

/// The three products of a layer's passes at (rows, din, dout), with A a strided view (a
/// chaser's columns of a wider batch row, as the critic reads them):
/// forward Z = X W, weight gradient X^T dZ, input gradient dZ W^T.
fn each_product(rows: usize, din: usize, dout: usize, f: &mut Check) {
    let stride = din + 3;
    let x = random(rows * stride, 1);
    let w = random(din * dout, 2);
    let dz = random(rows * dout, 3);
    f(
        "forward",
        (rows, dout, din),
        Operand::rows(&x, stride),
        Operand::rows(&w, dout),
    );
    f(
        "weight gradient",
        (din, dout, rows),
        Operand::rows(&x, stride).t(),
        Operand::rows(&dz, dout),
    );
    f(
        "input gradient",
        (rows, din, dout),
        Operand::rows(&dz, dout),
        Operand::rows(&w, dout).t(),
    );
}

/// The update round's layers (critic 60-64-64-1, actor 18-64-64-2) and shapes with every tail
/// of the 4-row, 8- and 4-column blocks and of the 64-long slices of the inner index.
const SHAPES: [(usize, usize, usize); 10] = [
    (256, 60, 64),
    (256, 64, 64),
    (256, 64, 1),
    (256, 64, 2),
    (256, 18, 64),
    (7, 5, 3),
    (13, 9, 11),
    (3, 1, 6),
    (1, 4, 13),
    (200, 7, 5),
];

#[test]
fn the_ordered_kernel_gives_the_bits_of_its_definition() {
    for (rows, din, dout) in SHAPES {
        each_product(rows, din, dout, &mut |what, (m, n, k), a, b| {
            let mut want = vec![0f32; m * n];
            plain((m, n, k), &mut want, a, b);
            let mut got = vec![f32::NAN; m * n];
            ordered((m, n, k), &mut got, a, b, &mut vec![1.0; 5]);
            let same = same_bits(&got, &want);
            assert!(
                same,
                "{what} at rows {rows}, din {din}, dout {dout}: not the same bits"
            );
        });
    }
}

#[test]
fn the_builds_product_agrees_with_the_ordered_one_to_rounding() {
    for (rows, din, dout) in SHAPES {
        each_product(rows, din, dout, &mut |what, (m, n, k), a, b| {
            let mut want = vec![0f32; m * n];
            plain((m, n, k), &mut want, a, b);
            let mut got = vec![f32::NAN; m * n];
            product((m, n, k), &mut got, a, b, &mut Vec::new());
            // Sums of k products of numbers in [-1, 1]: a relative error of k ulps is generous.
            let tol = k as f32 * f32::EPSILON;
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).abs() <= tol * (1.0 + w.abs()),
                    "{what} at rows {rows}, din {din}, dout {dout}: {g} vs {w}"
                );
            }
        });
    }
}

#[test]
fn an_empty_inner_index_gives_zeros() {
    let mut dst = vec![f32::NAN; 6];
    ordered(
        (2, 3, 0),
        &mut dst,
        Operand::rows(&[], 0),
        Operand::rows(&[], 3),
        &mut Vec::new(),
    );
    assert_eq!(dst, vec![0.0; 6]);
}

/// Natively the inner index goes to `gemm` in blocks of `GEMM_KC` (512), each block's sum added
/// to the last: a weight gradient at batch 1024 is the first block's product plus the second's,
/// bit for bit, on every machine (gemm's own blocks would follow the first-level cache).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn native_products_sum_the_inner_index_in_blocks_of_512() {
    use maddpg_e::matmul::GEMM_KC;
    let (m, n, k) = (64, 64, 2 * GEMM_KC + 100);
    let x = random(k * m, 4);
    let dz = random(k * n, 5);
    let mut whole = vec![0f32; m * n];
    product(
        (m, n, k),
        &mut whole,
        Operand::rows(&x, m).t(),
        Operand::rows(&dz, n),
        &mut Vec::new(),
    );
    let mut sum = vec![0f32; m * n];
    for p0 in (0..k).step_by(GEMM_KC) {
        let kb = (k - p0).min(GEMM_KC);
        let mut part = vec![0f32; m * n];
        let (a, b) = (
            Operand::rows(&x[p0 * m..], m).t(),
            Operand::rows(&dz[p0 * n..], n),
        );
        product((m, n, kb), &mut part, a, b, &mut Vec::new());
        for (s, v) in sum.iter_mut().zip(&part) {
            // The first block's sum is stored as it is (0 + v = v for every v but -0).
            *s = if p0 == 0 { *v } else { *s + v };
        }
    }
    let same = same_bits(&whole, &sum);
    assert!(same, "the blocks of 512 are not the product's");
}

/// The AVX-512 build gives the AVX2 build's bits (src/learn/matmul/avx2_order.rs): on an
/// AVX-512 CPU its product, AVX-512 for the packed microkernel and AVX2 for the narrow paths,
/// against `gemm`'s AVX2 code alone, on the update round's shapes at the batches the presets
/// use and below and above the narrow paths' bounds (256 outputs, one row or column, an inner
/// index of 2), with wider hidden layers and an inner index over two blocks of 512. On a CPU
/// without AVX-512 both are the AVX2 code.
#[cfg(all(feature = "avx512", target_arch = "x86_64"))]
#[test]
fn the_avx512_build_gives_the_avx2_builds_bits() {
    use maddpg_e::matmul::avx2_product;
    let nets = [
        (60, 64),
        (64, 64),
        (64, 1),
        (18, 64),
        (64, 2),
        (64, 16),
        (44, 128),
        (128, 256),
    ];
    let mut shapes: Vec<(usize, usize, usize)> = Vec::new();
    for rows in [1, 2, 3, 7, 64, 127, 128, 129, 256, 257, 1000, 1024, 1100] {
        for (din, dout) in nets {
            shapes.push((rows, din, dout));
        }
    }
    shapes.extend(SHAPES);
    // The build's product (m, n, k) against gemm's AVX2 code alone, bit for bit, for the layer
    // (rows, din, dout).
    type Dims = (usize, usize, usize);
    fn agree(what: &str, (rows, din, dout): Dims, (m, n, k): Dims, a: Operand, b: Operand) {
        let mut want = vec![f32::NAN; m * n];
        avx2_product((m, n, k), &mut want, a, b);
        let mut got = vec![f32::NAN; m * n];
        product((m, n, k), &mut got, a, b, &mut Vec::new());
        assert!(
            same_bits(&got, &want),
            "{what} at rows {rows}, din {din}, dout {dout}: not the AVX2 build's bits"
        );
    }
    for (rows, din, dout) in shapes {
        each_product(rows, din, dout, &mut |what, mnk, a, b| {
            agree(what, (rows, din, dout), mnk, a, b)
        });
        // The input gradient by an actor's own two action columns (fastmlp::backward).
        let w = random(din * dout, 6);
        let dz = random(rows * dout, 7);
        let cols = din.min(2);
        let (a, b) = (
            Operand::rows(&dz, dout),
            Operand::rows(&w[..cols * dout], dout).t(),
        );
        agree(
            "action columns",
            (rows, din, dout),
            (rows, cols, dout),
            a,
            b,
        );
    }
}
