//! The field's statistics (`src/experiments/stats.rs`) against rliable itself. The fixtures are
//! written by `tests/python/rliable_oracle.py` from PyPI's rliable 1.2.0; the committed copy is
//! compiled in, and `make test` writes a fresh one under `target/` first and names it in
//! `RLIABLE_CASES`, so that natively the installed rliable is the oracle. Point estimates must
//! agree to rounding; an interval's ends, drawn from rliable's own resamples, must fall within
//! 1.5 percentile points of their rank in ours (two bootstraps from different generators).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use maddpg_e::experiments::stats::{
    bootstrap, bootstrap_stats, improvement, improvement_stats, iqm, mean, percentile,
    probability_of_improvement, BOOTSTRAP_SEED, RESAMPLES,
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

fn agree(case: &str, what: &str, point: f64, ours: &[f64], theirs: &Theirs) {
    assert!(
        (point - theirs.point).abs() <= 1e-9 * (1.0 + theirs.point.abs()),
        "{case} {what}: point {point} against rliable's {}",
        theirs.point
    );
    // rliable's interval ends are the 2.5th and 97.5th percentiles of its own 10,000 resamples;
    // each must lie within 1.5 percentile points of that rank in ours (the Monte Carlo spread
    // of a quantile at 10,000 resamples is about 0.16 points; on data with few distinct values a
    // fixed distance would not do, since the percentile jumps between atoms).
    let eps = 1e-9 * (1.0 + theirs.point.abs());
    for (end, q, b) in [("lo", 2.5, theirs.lo), ("hi", 97.5, theirs.hi)] {
        let (lo, hi) = (percentile(ours, q - 1.5), percentile(ours, q + 1.5));
        assert!(
            lo - eps <= b && b <= hi + eps,
            "{case} {what}: rliable's {end} {b} is outside our [{lo}, {hi}] (percentiles {} to {})",
            q - 1.5,
            q + 1.5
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
        let dist = |stat| bootstrap_stats(&c.x, stat, RESAMPLES, &mut rng());
        agree(&c.name, "IQM", iqm(&c.x), &dist(iqm), &c.iqm);
        agree(&c.name, "mean", mean(&c.x), &dist(mean), &c.mean);
        let p = probability_of_improvement(&c.x, &c.y);
        let poi = improvement_stats(&c.x, &c.y, RESAMPLES, &mut rng());
        agree(&c.name, "P(X > Y)", p, &poi, &c.poi);
        // The intervals the summaries report are those distributions' 2.5th and 97.5th
        // percentiles.
        let (d, b) = (dist(iqm), bootstrap(&c.x, iqm, RESAMPLES, &mut rng()));
        assert_eq!(
            (b.point, b.lo, b.hi),
            (iqm(&c.x), percentile(&d, 2.5), percentile(&d, 97.5))
        );
        let i = improvement(&c.x, &c.y, RESAMPLES, &mut rng());
        assert_eq!(
            (i.point, i.lo, i.hi),
            (p, percentile(&poi, 2.5), percentile(&poi, 97.5))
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
