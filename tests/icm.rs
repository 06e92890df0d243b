//! The curiosity module's two paths (candle's and the hand-written passes of the fast engine)
//! agree: the bonus on random networks and inputs, before and after updates; the update's loss
//! and parameters after several Adam steps. The trainer uses the fast path unless
//! `train.icm.fast` is off.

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
    let mut icm = Icm::new(
        &cfg,
        maddpg_e::world::Team::default(),
        true,
        &mut Rng::new(3),
    )
    .unwrap();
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
fn the_fast_update_equals_candles() {
    // Two modules from the same seed, one stepped by each path on the same batches: losses and
    // every parameter agree to float rounding after several Adam steps (clipping included:
    // 0.05 is below the gradients' norms, 1e9 never clips).
    for clip in [0.05, 1e9] {
        let cfg = IcmConfig::default();
        let mut fast = Icm::new(
            &cfg,
            maddpg_e::world::Team::default(),
            true,
            &mut Rng::new(4),
        )
        .unwrap();
        let mut slow = Icm::new(
            &cfg,
            maddpg_e::world::Team::default(),
            false,
            &mut Rng::new(4),
        )
        .unwrap();
        for round in 0..5 {
            let b = common::random_batch(96, 20 + round, 4);
            let (lf, ls) = (
                fast.update(&b, clip).unwrap(),
                slow.update(&b, clip).unwrap(),
            );
            assert!(
                (lf - ls).abs() <= 1e-5 * ls.abs().max(1.0),
                "round {round}: {lf} vs {ls}"
            );
        }
        for ((name, x), (_, y)) in fast.named_vars().iter().zip(slow.named_vars().iter()) {
            let x: Vec<f32> = x.as_tensor().flatten_all().unwrap().to_vec1().unwrap();
            let y: Vec<f32> = y.as_tensor().flatten_all().unwrap().to_vec1().unwrap();
            let worst = x
                .iter()
                .zip(&y)
                .map(|(a, b)| (a - b).abs())
                .fold(0f32, f32::max);
            assert!(worst <= 1e-5, "clip {clip}, {name}: differs by {worst}");
        }
        let b = common::random_batch(1, 99, 2);
        assert_close(
            &fast.bonus(&b.obs, &b.act, &b.next_obs).unwrap(),
            &slow.bonus(&b.obs, &b.act, &b.next_obs).unwrap(),
            "bonus after the updates",
        );
    }
}

#[test]
fn the_trainer_uses_the_fast_path_unless_asked_not_to() {
    // One episode before any update: the logged bonus of the two ways agrees to rounding, and
    // differs in the last bits (were both candle's, they would be identical).
    let run = |fast: bool| {
        let mut cfg = Config::preset("touch").unwrap();
        cfg.train.algorithm = Algorithm::MaddpgIcm;
        cfg.train.episodes = 1;
        cfg.train.icm.fast = fast;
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
    assert!(Config::default().train.icm.fast);
    // Its first name still reads (a committed comparison's config uses it), merged or whole.
    let cfg = Config::default().set("train.icm.fast_bonus=false").unwrap();
    assert!(!cfg.train.icm.fast);
    let mut whole = serde_json::to_value(Config::default()).unwrap();
    let icm = whole["train"]["icm"].as_object_mut().unwrap();
    icm.remove("fast");
    icm.insert("fast_bonus".into(), false.into());
    let direct: Config = serde_json::from_value(whole.clone()).unwrap();
    assert!(!direct.train.icm.fast);
    assert!(
        !Config::from_json(&whole.to_string())
            .unwrap()
            .train
            .icm
            .fast
    );
}
