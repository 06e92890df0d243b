//! The curiosity module's two bonuses (candle's and the hand-written one-row passes of the fast
//! engine) agree on random networks and inputs, before and after an update, and the trainer
//! uses the fast one unless `train.icm.fast_bonus` is off.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use maddpg_e::config::{Algorithm, Config, IcmConfig};
use maddpg_e::icm::Icm;
use maddpg_e::rng::Rng;
use maddpg_e::trainer::Trainer;

fn assert_close(fast: &[f32], reference: &[f32], what: &str) {
    assert_eq!(fast.len(), 3, "{what}: one bonus per chaser");
    for (a, b) in fast.iter().zip(reference) {
        let tol = 1e-5 * b.abs().max(1.0);
        assert!((a - b).abs() <= tol, "{what}: fast {a} vs candle {b}");
    }
}

#[test]
fn the_fast_bonus_equals_candles_before_and_after_updates() {
    let cfg = IcmConfig {
        eta: 0.7, // not 1, so that the scale is checked too
        ..IcmConfig::default()
    };
    let mut icm = Icm::new(&cfg, true, &mut Rng::new(3)).unwrap();
    let mut rng = Rng::new(9);
    let (mut o, mut a, mut n) = (
        vec![0f32; common::OBS],
        vec![0f32; 6],
        vec![0f32; common::OBS],
    );
    for round in 0..4 {
        for k in 0..5 {
            rng.fill_uniform(&mut o, 1.0);
            rng.fill_uniform(&mut a, 1.0);
            rng.fill_uniform(&mut n, 1.0);
            let fast = icm.bonus(&o, &a, &n).unwrap();
            let candle = icm.bonus_candle(&o, &a, &n).unwrap();
            assert!(candle.iter().all(|b| *b > 0.0));
            assert_close(&fast, &candle, &format!("round {round}, input {k}"));
        }
        // An update changes the parameters; the fast bonus must not use a stale copy.
        let before = icm.bonus(&o, &a, &n).unwrap();
        icm.update(&common::random_batch(64, round, 5), 0.5)
            .unwrap();
        let after = icm.bonus(&o, &a, &n).unwrap();
        assert_ne!(before, after, "round {round}: the update changed nothing");
        assert_close(
            &after,
            &icm.bonus_candle(&o, &a, &n).unwrap(),
            "after update",
        );
    }
}

#[test]
fn the_trainer_uses_the_fast_bonus_unless_asked_not_to() {
    // One episode before any update: the logged bonus of the two ways agrees to rounding, and
    // differs in the last bits (were both candle's, they would be identical).
    let run = |fast: bool| {
        let mut cfg = Config::preset("browser").unwrap();
        cfg.train.algorithm = Algorithm::MaddpgIcm;
        cfg.train.episodes = 1;
        cfg.train.icm.fast_bonus = fast;
        let mut tr = Trainer::new(cfg).unwrap();
        tr.run_episode().unwrap();
        let row = tr.take_rows().remove(0);
        assert_eq!(tr.updates(), 0);
        row.intrinsic_mean
    };
    let (fast, candle) = (run(true), run(false));
    assert!(candle > 0.0);
    assert!((fast - candle).abs() <= 1e-5 * candle, "{fast} vs {candle}");
    assert_ne!(fast, candle, "the fast bonus was not used");
    assert!(Config::default().train.icm.fast_bonus);
}
