//! The TD3 / MATD3 options of the fast engine (`train.twin_critics`, `train.target_noise`,
//! `train.policy_delay`) against what they must reduce to: twin critics that start equal learn
//! exactly as one critic does, a zero clip cancels the smoothing, a delayed round leaves the
//! actors and targets alone, and the candle engine refuses them by name.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use candle_core::Var;
use maddpg_e::config::{Config, Engine, TrainConfig};
use maddpg_e::maddpg::Maddpg;
use maddpg_e::replay::Batch;
use maddpg_e::rng::Rng;

/// Seeded random transitions with rewards in [-1, 1] and every third one terminal.
fn batch(size: usize, seed: u64) -> Batch {
    common::random_batch(size, seed, 3)
}

/// Every parameter by checkpoint name, as plain numbers.
fn params(m: &Maddpg) -> Vec<(String, Vec<f32>)> {
    m.named_vars()
        .into_iter()
        .map(|(n, v): (String, Var)| (n, v.as_tensor().flatten_all().unwrap().to_vec1().unwrap()))
        .collect()
}

/// The parameters whose name starts with one of `prefixes`.
fn only(p: &[(String, Vec<f32>)], prefixes: &[&str]) -> Vec<(String, Vec<f32>)> {
    p.iter()
        .filter(|(n, _)| prefixes.iter().any(|x| n.starts_with(x)))
        .cloned()
        .collect()
}

/// Sets critic 2 and its target to critic 1's values.
fn copy_critic_into_critic2(m: &Maddpg) {
    let c2 = m.critic2_vm.as_ref().unwrap().data().lock().unwrap();
    let t2 = m.target_critic2_vm.as_ref().unwrap().data().lock().unwrap();
    for (name, var) in m.critic_vm.data().lock().unwrap().iter() {
        let twin = name.replacen("critic", "critic2", 1);
        c2[&twin].set(var.as_tensor()).unwrap();
        t2[&twin].set(var.as_tensor()).unwrap();
    }
}

#[test]
fn twin_critics_that_start_equal_learn_as_one_critic() {
    // min(Q'_1, Q'_2) = Q'_1 when the critics are equal, and both then take the same steps; so
    // actor, critic 1 and their targets follow the single-critic run to float rounding.
    let one = TrainConfig::default();
    let two = TrainConfig {
        twin_critics: true,
        ..one
    };
    let mut a = Maddpg::new(&one, maddpg_e::world::Team::default(), &mut Rng::new(5)).unwrap();
    let mut b = Maddpg::new(&two, maddpg_e::world::Team::default(), &mut Rng::new(5)).unwrap();
    copy_critic_into_critic2(&b);
    let mut rng = Rng::new(0);
    for round in 0..4 {
        let batch = batch(64, 30 + round);
        let (la, lb) = (
            a.update_round(&batch, &mut rng).unwrap(),
            b.update_round(&batch, &mut rng).unwrap(),
        );
        assert!((la.critic - lb.critic).abs() < 1e-6 * (1.0 + la.critic.abs()));
        assert!((la.actor - lb.actor).abs() < 1e-6 * (1.0 + la.actor.abs()));
    }
    let (pa, pb) = (params(&a), params(&b));
    assert_eq!(
        pb.len(),
        pa.len() * 3 / 2,
        "critic2 and its target are checkpointed"
    );
    let shared = ["actor", "critic.", "target.actor", "target.critic."];
    for ((na, va), (nb, vb)) in only(&pa, &shared).iter().zip(only(&pb, &shared)) {
        assert_eq!(na, &nb);
        for (x, y) in va.iter().zip(&vb) {
            assert!((x - y).abs() < 1e-6, "{na}: {x} vs {y}");
        }
    }
    // And the second critic took the first one's steps.
    for ((_, v1), (_, v2)) in only(&pb, &["critic."]).iter().zip(only(&pb, &["critic2."])) {
        assert_eq!(v1, &v2);
    }
}

#[test]
fn a_zero_clip_cancels_target_smoothing_but_still_draws() {
    let plain = TrainConfig::default();
    let clipped = TrainConfig {
        target_noise: 0.2,
        target_noise_clip: 0.0,
        ..plain
    };
    let smooth = TrainConfig {
        target_noise: 0.2,
        ..plain
    };
    let b = batch(48, 2);
    let run = |cfg: &TrainConfig| {
        let mut m = Maddpg::new(cfg, maddpg_e::world::Team::default(), &mut Rng::new(8)).unwrap();
        let mut rng = Rng::new(1);
        let l = m.update_round(&b, &mut rng).unwrap();
        (l.critic, rng.next_u64())
    };
    let (p, c, s) = (run(&plain), run(&clipped), run(&smooth));
    assert_eq!(p.0, c.0, "noise clipped to 0 changes nothing");
    assert_ne!(p.1, c.1, "the noise is drawn from the one RNG");
    assert_eq!(c.1, s.1, "one draw per target action either way");
    assert_ne!(p.0, s.0, "smoothing changes the critic's targets");
}

#[test]
fn a_delayed_round_leaves_actors_and_targets_alone() {
    let cfg = TrainConfig {
        policy_delay: 2,
        ..TrainConfig::default()
    };
    let mut m = Maddpg::new(&cfg, maddpg_e::world::Team::default(), &mut Rng::new(4)).unwrap();
    let mut rng = Rng::new(0);
    let fixed = ["actor", "target."];
    let before = only(&params(&m), &fixed);
    let critic_before = only(&params(&m), &["critic."]);
    m.update_round(&batch(32, 1), &mut rng).unwrap();
    assert_eq!(
        only(&params(&m), &fixed),
        before,
        "round 1 of 2: critics only"
    );
    assert_ne!(only(&params(&m), &["critic."]), critic_before);
    m.update_round(&batch(32, 2), &mut rng).unwrap();
    let after = only(&params(&m), &fixed);
    for ((n, v0), (_, v1)) in before.iter().zip(&after) {
        assert_ne!(v0, v1, "round 2 of 2 steps {n}");
    }
}

#[test]
fn the_candle_engine_refuses_the_td3_options_by_name() {
    let base = Config::default().set("train.engine=candle").unwrap();
    for (field, want) in [
        ("train.twin_critics=true", "train.twin_critics = true"),
        ("train.target_noise=0.2", "train.target_noise = 0.2"),
        ("train.policy_delay=2", "train.policy_delay = 2"),
    ] {
        let err = base.set(field).unwrap_err().to_string();
        assert!(
            err.contains(want) && err.contains("need train.engine = fast"),
            "{err}"
        );
    }
    let err = Config::default()
        .set("train.policy_delay=0")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("train.policy_delay = 0 is outside [1, 1000]"),
        "{err}"
    );
    assert_eq!(Config::default().train.engine, Engine::Fast);
}
