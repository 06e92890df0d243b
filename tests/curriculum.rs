//! `train.penalty_ramp`: the critics learn from r2-r4 scaled by `min(1, episode / ramp)`, while
//! the reported returns stay the task's own. Checked on runs that never update (so that every
//! run takes the same steps): the metric rows agree, and the replay's rewards differ from the
//! unramped run's by exactly the unscaled part of the penalties.
//!
//! `train.success_ramp`: eq. 15's distance clause relaxed by `2 R_t max(0, 1 - m / ramp)` in
//! training episode m, the overlap clauses kept; checked on the trainer's per-episode tolerance
//! and on a constructed state.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use glam::DVec2;
use maddpg_e::config::{Config, Criterion, Start, TargetBehaviour};
use maddpg_e::rng::Rng;
use maddpg_e::scenario::{Scenario, StartState};
use maddpg_e::trainer::Trainer;

/// Four short episodes of MADDPG on random starts, before any update.
fn run(ramp: usize) -> (Vec<(f64, usize, usize)>, Vec<f32>) {
    let mut cfg = common::frozen_config(4, 5);
    cfg.train.penalty_ramp = ramp;
    cfg.task.target = TargetBehaviour::Static;
    let mut t = Trainer::new(cfg).unwrap();
    let mut rows = Vec::new();
    while !t.finished() {
        t.run_episode().unwrap();
        rows.extend(
            t.take_rows()
                .iter()
                .map(|r| (r.return_ext, r.collisions, r.steps)),
        );
    }
    let (_, records) = common::run_to_end(&mut t);
    // A record: obs [3 * 18] | act [3 * 2] | rew [3] | next_obs | terminated; the team reward
    // is the same for the three critics.
    let rew = records.iter().map(|r| r[3 * 18 + 6]).collect();
    (rows, rew)
}

#[test]
fn the_ramp_scales_what_the_critics_learn_and_nothing_reported() {
    let (rows0, rew0) = run(0);
    let (rows2, rew2) = run(2);
    let (rows4, rew4) = run(4);
    // The same steps, the same reported returns and collisions.
    assert_eq!(rows0, rows2);
    assert_eq!(rows0, rows4);
    assert!(
        rows0.iter().map(|r| r.1).sum::<usize>() > 0,
        "no collision to scale"
    );
    let steps: Vec<usize> = rows0.iter().map(|r| r.2).collect();
    assert_eq!(rew0.len(), steps.iter().sum::<usize>());
    // What the ramp removed per step: (1 - s) times the (negative) penalties' team mean.
    let removed = |rew: &[f32]| -> Vec<f64> {
        rew.iter()
            .zip(&rew0)
            .map(|(a, b)| (*a - *b) as f64)
            .collect()
    };
    let (d2, d4) = (removed(&rew2), removed(&rew4));
    let mut at = 0;
    let mut strict = 0;
    for (ep, &n) in steps.iter().enumerate() {
        // Factors of episode ep (0-based): ramp 2 gives 0, 0.5, 1, 1; ramp 4 gives 0, 0.25,
        // 0.5, 0.75. So what ramp 4 removes is (1 - s4) / (1 - s2) of what ramp 2 removes,
        // and ramp 2 removes nothing from episode 3 on.
        let s2 = (ep as f64 / 2.0).min(1.0);
        let s4 = ep as f64 / 4.0;
        for k in at..at + n {
            assert!(
                d4[k] >= -1e-6,
                "episode {ep}, step {k}: a penalty added, {}",
                d4[k]
            );
            if s2 < 1.0 {
                let want = d2[k] * (1.0 - s4) / (1.0 - s2);
                assert!(
                    (d4[k] - want).abs() < 1e-5,
                    "episode {ep}, step {k}: {} != {want}",
                    d4[k]
                );
            } else {
                assert!(
                    d2[k].abs() < 1e-6,
                    "episode {ep}, step {k}: full penalties, {}",
                    d2[k]
                );
            }
            strict += (d4[k] > 1e-3) as usize;
        }
        at += n;
    }
    assert!(strict > 0, "no penalty was scaled");
}

#[test]
fn the_success_ramp_shrinks_from_touch_to_eq15_over_its_episodes() {
    let mut cfg = Config::preset("touch").unwrap();
    cfg.task.criterion = Criterion::Contain;
    cfg.task.start = Start::Random;
    cfg.train.episodes = 6;
    cfg.train.learning_starts = 10_000;
    cfg.train.success_ramp = 4;
    let mut t = Trainer::new(cfg.clone()).unwrap();
    // R_t = 0.05: 2 R_t (1 - m / 4) for m = 0..3, then 0.
    for want in [0.1, 0.075, 0.05, 0.025, 0.0, 0.0] {
        t.run(1).unwrap(); // the episode starts on its first step
        assert!(!t.between_episodes(), "an episode of one step");
        let got = t.scenario().contain_slack;
        assert!((got - want).abs() < 1e-15, "{got} != {want}");
        t.run_episode().unwrap();
    }
    assert!(t.finished());
    // Without the ramp, eq. 15 from the first episode.
    cfg.train.success_ramp = 0;
    let mut t = Trainer::new(cfg).unwrap();
    t.run(1).unwrap();
    assert_eq!(t.scenario().contain_slack, 0.0);
}

#[test]
fn the_relaxed_test_keeps_eq15s_overlap_clauses() {
    let v = DVec2::new;
    let outcome = |chasers: [DVec2; 3], slack: f64| {
        let mut cfg = Config::default();
        cfg.task.target = TargetBehaviour::Static;
        cfg.task.criterion = Criterion::Contain;
        let mut sc = Scenario::new(&cfg);
        sc.reset_to(
            &StartState {
                chasers: chasers.to_vec(),
                target: v(0.5, 0.0),
                obstacles: vec![v(-0.6, -0.6), v(-0.6, 0.6)],
            },
            &[0.0; 4],
        );
        sc.contain_slack = slack;
        let out = sc.step(&[[0.0, 0.0]; 3], None, &mut Rng::new(0));
        (out.searched[0], out.terminated)
    };
    // Chaser 0 is 0.1 from the target: outside eq. 15's 0.025, inside touch's 0.125.
    let apart = [v(0.6, 0.0), v(0.0, 0.5), v(0.0, -0.5)];
    assert_eq!(outcome(apart, 0.0), (false, false));
    assert_eq!(outcome(apart, 0.1), (true, true));
    // 0.1 tolerates 0.025 + 0.1 = 0.125 and no more: at 0.13 nothing.
    let farther = [v(0.63, 0.0), v(0.0, 0.5), v(0.0, -0.5)];
    assert_eq!(outcome(farther, 0.1), (false, false));
    // Relaxed and close enough, but overlapping chaser 1 (0.1 apart < 0.15): no success.
    let crowded = [v(0.6, 0.0), v(0.6, 0.1), v(0.0, -0.5)];
    assert_eq!(outcome(crowded, 0.1), (false, false));
}

#[test]
fn the_success_ramp_needs_contain() {
    let mut cfg = Config::preset("touch").unwrap();
    cfg.task.criterion = Criterion::Touch;
    cfg.train.success_ramp = 100;
    let err = cfg.validate().unwrap_err().to_string();
    assert!(
        err.contains("train.success_ramp = 100") && err.contains("task.criterion = contain"),
        "{err}"
    );
    cfg.train.success_ramp = cfg.train.episodes + 1;
    cfg.task.criterion = Criterion::Contain;
    let err = cfg.validate().unwrap_err().to_string();
    assert!(err.contains("train.success_ramp"), "{err}");
}
