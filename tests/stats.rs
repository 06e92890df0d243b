//! The field's statistics (`src/experiments/stats.rs`) against rliable itself. The fixtures are
//! written by `tests/python/rliable_oracle.py` from PyPI's rliable 1.2.0; the committed copy is
//! compiled in, and `make test` writes a fresh one under `target/` first and names it in
//! `RLIABLE_CASES`, so that natively the installed rliable is the oracle. Point estimates must
//! agree to rounding; an interval's ends within a tenth of its width (two bootstraps of 10,000
//! resamples from different generators: the Monte Carlo spread of a percentile).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use maddpg_e::experiments::stats::{
    bootstrap, improvement, iqm, mean, probability_of_improvement, Interval, BOOTSTRAP_SEED,
    RESAMPLES,
};
use maddpg_e::rng::Rng;
use serde::Deserialize;

const FIXTURES: &str = include_str!("fixtures/rliable/cases.json");

#[derive(Deserialize)]
struct Theirs {
    point: f64,
    lo: f64,
    hi: f64,
}

#[derive(Deserialize)]
struct Case {
    name: String,
    x: Vec<f64>,
    y: Vec<f64>,
    iqm: Theirs,
    mean: Theirs,
    poi: Theirs,
}

#[derive(Deserialize)]
struct Doc {
    cases: Vec<Case>,
}

fn agree(case: &str, what: &str, ours: Interval, theirs: &Theirs) {
    assert!(
        (ours.point - theirs.point).abs() <= 1e-9 * (1.0 + theirs.point.abs()),
        "{case} {what}: point {} against rliable's {}",
        ours.point,
        theirs.point
    );
    let tol = 0.1 * (theirs.hi - theirs.lo) + 1e-9;
    for (end, a, b) in [("lo", ours.lo, theirs.lo), ("hi", ours.hi, theirs.hi)] {
        assert!(
            (a - b).abs() <= tol,
            "{case} {what}: {end} {a} against rliable's {b} (tolerance {tol})"
        );
    }
}

#[test]
fn iqm_mean_and_improvement_agree_with_rliable() {
    let fresh = std::env::var("RLIABLE_CASES")
        .ok()
        .filter(|_| cfg!(not(target_arch = "wasm32")))
        .map(|p| std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("RLIABLE_CASES={p}: {e}")));
    let doc: Doc = serde_json::from_str(fresh.as_deref().unwrap_or(FIXTURES)).unwrap();
    assert!(
        doc.cases.len() >= 4,
        "fixtures hold {} cases",
        doc.cases.len()
    );
    for c in &doc.cases {
        let rng = || Rng::new(BOOTSTRAP_SEED);
        agree(
            &c.name,
            "IQM",
            bootstrap(&c.x, iqm, RESAMPLES, &mut rng()),
            &c.iqm,
        );
        agree(
            &c.name,
            "mean",
            bootstrap(&c.x, mean, RESAMPLES, &mut rng()),
            &c.mean,
        );
        agree(
            &c.name,
            "P(X > Y)",
            improvement(&c.x, &c.y, RESAMPLES, &mut rng()),
            &c.poi,
        );
    }
}

#[test]
fn the_statistics_by_hand() {
    // IQM of 10 values: the lowest 2 and the highest 2 go; of 5, one each end.
    let ten = [9.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 100.0];
    assert_eq!(iqm(&ten), (3.0 + 4.0 + 5.0 + 6.0 + 7.0 + 8.0) / 6.0);
    assert_eq!(iqm(&[5.0, 1.0, 3.0, 2.0, 4.0]), 3.0);
    // P(X > Y): pairs x > y count 1, ties a half; the same values give 0.5.
    assert_eq!(probability_of_improvement(&[2.0, 2.0], &[1.0, 2.0]), 0.75);
    assert_eq!(probability_of_improvement(&[1.0, 2.0], &[1.0, 2.0]), 0.5);
    assert_eq!(probability_of_improvement(&[0.0], &[1.0]), 0.0);
    // A constant sample has a point interval; an interval holds its point for these data.
    let c = bootstrap(&[0.5; 10], iqm, 1000, &mut Rng::new(1));
    assert_eq!((c.point, c.lo, c.hi), (0.5, 0.5, 0.5));
    let w = bootstrap(&ten, mean, 1000, &mut Rng::new(1));
    assert!(w.lo < w.point && w.point < w.hi, "{w:?}");
    // Seeded: the same resamples every time.
    assert_eq!(w, bootstrap(&ten, mean, 1000, &mut Rng::new(1)));
}
