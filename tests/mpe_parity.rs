//! The `mpe` dynamics against MPE2 itself. The fixtures are written by
//! `tests/python/mpe2_oracle.py` from the real MPE2. The committed copy is compiled in with
//! `include_str!`, so that the same check runs natively and under wasm; `make test` writes a
//! fresh one under `target/` first and names it in `MPE2_CASES`, so that natively the installed
//! MPE2 is the oracle without touching a tracked file.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use maddpg_e::rollout::{run, RolloutInput};
use serde::Deserialize;

const FIXTURES: &str = include_str!("fixtures/mpe2/cases.json");
const TOL: f64 = 1e-4;

#[derive(Deserialize)]
struct Expected {
    chasers: [[f64; 2]; 3],
    chaser_velocities: [[f64; 2]; 3],
    target: [f64; 2],
    target_velocity: [f64; 2],
}

#[derive(Deserialize)]
struct Case {
    name: String,
    input: RolloutInput,
    expected: Vec<Expected>,
}

#[derive(Deserialize)]
struct Doc {
    steps: usize,
    cases: Vec<Case>,
}

fn close(case: &str, t: usize, what: &str, ours: [f64; 2], theirs: [f64; 2]) {
    for k in 0..2 {
        let d = (ours[k] - theirs[k]).abs();
        assert!(
            d <= TOL,
            "{case} step {t} {what}[{k}]: ours {} vs MPE2 {} (|diff| {d:e})",
            ours[k],
            theirs[k]
        );
    }
}

#[test]
fn mpe_dynamics_match_mpe2_at_every_step() {
    let fresh = std::env::var("MPE2_CASES")
        .ok()
        .filter(|_| cfg!(not(target_arch = "wasm32")))
        .map(|p| std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("MPE2_CASES={p}: {e}")));
    let doc: Doc = serde_json::from_str(fresh.as_deref().unwrap_or(FIXTURES)).unwrap();
    assert!(
        doc.cases.len() >= 6,
        "fixtures hold {} cases",
        doc.cases.len()
    );
    let mut contacts_seen = false;
    for case in &doc.cases {
        let out = run(&case.input).unwrap();
        assert_eq!(out.steps.len(), doc.steps);
        assert_eq!(case.expected.len(), doc.steps);
        for (t, (ours, theirs)) in out.steps.iter().zip(&case.expected).enumerate() {
            for i in 0..3 {
                close(
                    &case.name,
                    t,
                    &format!("chaser{i}.pos"),
                    ours.chasers[i],
                    theirs.chasers[i],
                );
                close(
                    &case.name,
                    t,
                    &format!("chaser{i}.vel"),
                    ours.chaser_velocities[i],
                    theirs.chaser_velocities[i],
                );
            }
            close(&case.name, t, "target.pos", ours.target, theirs.target);
            close(
                &case.name,
                t,
                "target.vel",
                ours.target_velocity,
                theirs.target_velocity,
            );
        }
        contacts_seen |= case.name.starts_with("crowded");
    }
    assert!(contacts_seen, "the fixtures include crowded starts");
}

/// The crowded start really exercises the contacts: without them the first step would differ.
#[test]
fn crowded_fixture_is_shaped_by_contact_forces() {
    let fresh = std::env::var("MPE2_CASES")
        .ok()
        .filter(|_| cfg!(not(target_arch = "wasm32")))
        .map(|p| std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("MPE2_CASES={p}: {e}")));
    let doc: Doc = serde_json::from_str(fresh.as_deref().unwrap_or(FIXTURES)).unwrap();
    let case = doc.cases.iter().find(|c| c.name == "crowded").unwrap();
    let a = case.input.actions[0];
    // Free motion from rest: v1 = accel * a * dt (p moves only from the next step on).
    let free = [a[0][0] * 3.0 * 0.1, a[0][1] * 3.0 * 0.1];
    let mpe2 = case.expected[0].chaser_velocities[0];
    let gap = ((free[0] - mpe2[0]).powi(2) + (free[1] - mpe2[1]).powi(2)).sqrt();
    assert!(
        gap > 0.1,
        "contact force changed chaser 0's velocity by only {gap}"
    );
}
