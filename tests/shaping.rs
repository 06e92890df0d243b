//! `train.approach_shaping`: the critics' rewards gain exactly the potential-based term
//! `k (d_i - gamma d_i')` (team mean), computed here from the stored observations themselves
//! (under `task.obs_target = bearing` an observation carries the target's distance), while
//! the steps taken and everything else in the records stay those of the unshaped run (the
//! terminal case, `k d_i`, is `src/learn/shaping.rs`'s doc test).

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use maddpg_e::config::ObsTarget;
use maddpg_e::obs::{field, obs_dim};
use maddpg_e::trainer::Trainer;
use maddpg_e::world::Team;

#[test]
fn the_critics_learn_from_the_reward_plus_the_potential_difference() {
    let mut plain_cfg = common::frozen_config(6, 3);
    plain_cfg.task.obs_target = ObsTarget::Bearing;
    let mut shaped_cfg = plain_cfg.clone();
    shaped_cfg.train.approach_shaping = 2.0;
    let (k, gamma) = (2.0f64, shaped_cfg.train.gamma);
    let mut plain = Trainer::new(plain_cfg).unwrap();
    let mut shaped = Trainer::new(shaped_cfg).unwrap();
    let (steps, plain_rows) = common::run_to_end(&mut plain);
    let (shaped_steps, shaped_rows) = common::run_to_end(&mut shaped);
    assert_eq!(steps, shaped_steps);
    assert_eq!(plain_rows.len(), shaped_rows.len());

    let (n, od) = (3, obs_dim(Team::default()));
    let dist = field("target_seen").unwrap().offset; // the distance, under `bearing`
    let (rew, next) = (n * od + 2 * n, n * od + 2 * n + n);
    for (p, s) in plain_rows.iter().zip(&shaped_rows) {
        let terminated = p[p.len() - 1] != 0.0;
        let mut f = 0.0;
        for i in 0..n {
            let before = p[i * od + dist] as f64;
            let after = p[next + i * od + dist] as f64;
            f += k * (before - if terminated { 0.0 } else { gamma * after }) / n as f64;
        }
        for i in 0..n {
            let got = (s[rew + i] - p[rew + i]) as f64;
            assert!((got - f).abs() < 1e-5, "chaser {i}: {got} against {f}");
        }
        // Everything but the rewards is the same record.
        assert_eq!(p[..rew], s[..rew]);
        assert_eq!(p[next..], s[next..]);
    }
    assert!(plain_rows.len() > 100);
}
