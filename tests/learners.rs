//! The learners: updates, clipping, soft targets, the trainer's emotion columns, checkpoints.
//! Runs natively and under `wasm-pack test --node` (the smoke training run included).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use candle_core::{Device, Tensor, Var};
use candle_nn::VarMap;
use maddpg_e::config::{Algorithm, Config, TrainConfig};
use maddpg_e::maddpg::Maddpg;
use maddpg_e::nets::{clip_grad_norm, soft_update};
use maddpg_e::replay::{Batch, Replay, Transition};
use maddpg_e::rng::Rng;
use maddpg_e::trainer::Trainer;

const OBS: usize = 3 * 18;

/// A seeded batch of random transitions with the given reward and terminal flag.
fn batch(size: usize, reward: f32, terminated: bool, seed: u64) -> Batch {
    let mut rng = Rng::new(seed);
    let mut rb = Replay::new(size, maddpg_e::world::Team::default());
    let (mut o, mut a, mut n) = (vec![0f32; OBS], vec![0f32; 6], vec![0f32; OBS]);
    for _ in 0..size {
        rng.fill_uniform(&mut o, 1.0);
        rng.fill_uniform(&mut a, 1.0);
        rng.fill_uniform(&mut n, 1.0);
        rb.push(&Transition {
            obs: &o,
            act: &a,
            rew: &[reward; 3],
            next_obs: &n,
            terminated,
        });
    }
    rb.sample(size, &mut rng)
}

fn small_train() -> TrainConfig {
    TrainConfig {
        critic_lr: 1e-3,
        actor_lr: 1e-3,
        ..TrainConfig::default()
    }
}

#[test]
fn critic_loss_falls_on_a_fixed_batch() {
    let mut m = Maddpg::new(
        &small_train(),
        maddpg_e::world::Team::default(),
        &mut Rng::new(1),
    )
    .unwrap();
    let b = batch(64, 1.0, false, 2);
    let first = m.update(&b).unwrap().critic;
    let mut last = first;
    for _ in 0..60 {
        last = m.update(&b).unwrap().critic;
    }
    assert!(
        first.is_finite() && last < 0.5 * first,
        "critic loss {first} -> {last}"
    );
}

#[test]
fn update_diagnostics_are_the_batch_q_the_reward_scale_and_raw_gradient_norms() {
    let mut m = Maddpg::new(
        &small_train(),
        maddpg_e::world::Team::default(),
        &mut Rng::new(1),
    )
    .unwrap();
    let b = batch(64, -2.5, false, 2);
    let q = m.q_values(&b).unwrap();
    let want_q = q.iter().flatten().map(|&x| x as f64).sum::<f64>() / (3.0 * 64.0);
    let l = m.update(&b).unwrap();
    // Q before the step, on the batch's own actions.
    assert!((l.q_mean - want_q).abs() < 1e-5, "{} vs {want_q}", l.q_mean);
    assert_eq!(l.reward_abs, 2.5);
    // Norms before clipping: a fresh critic's gradient on rewards of -2.5 is well over the clip.
    assert!(
        l.critic_grad > 0.5 && l.critic_grad.is_finite(),
        "{}",
        l.critic_grad
    );
    assert!(
        l.actor_grad > 0.0 && l.actor_grad.is_finite(),
        "{}",
        l.actor_grad
    );
}

#[test]
fn terminated_masks_the_bootstrap_and_truncation_does_not() {
    // Every transition pays 1. Terminal: Q -> 1. Not terminal: Q -> 1 + 0.98 Q' grows past 1.
    let cfg = TrainConfig {
        critic_lr: 1e-2,
        tau: 0.1,
        ..TrainConfig::default()
    };
    let mean_q = |terminated: bool| {
        let mut m = Maddpg::new(&cfg, maddpg_e::world::Team::default(), &mut Rng::new(3)).unwrap();
        let b = batch(64, 1.0, terminated, 4);
        for _ in 0..300 {
            m.update(&b).unwrap();
        }
        let q = m.q_values(&b).unwrap();
        q.iter().flatten().sum::<f32>() / (q.len() * q[0].len()) as f32
    };
    let (term, cont) = (mean_q(true), mean_q(false));
    assert!((term - 1.0).abs() < 0.1, "terminal Q {term}");
    assert!(cont > 1.5, "bootstrapped Q {cont}");
}

#[test]
fn gradient_clipping_per_chaser_by_hand() {
    // loss = sum(x * c): the gradient is c. Chaser 0's slice has norm 5 -> scaled to 0.5;
    // chaser 1's has norm 0.5 -> kept; chaser 2's norm 0.1 -> kept.
    let dev = &Device::Cpu;
    let x =
        Var::from_tensor(&Tensor::zeros((3, 1, 2), candle_core::DType::F32, dev).unwrap()).unwrap();
    let c = Tensor::new(&[[[3f32, 4.0]], [[0.3, 0.4]], [[0.06, 0.08]]], dev).unwrap();
    let loss = (x.as_tensor() * &c).unwrap().sum_all().unwrap();
    let mut grads = loss.backward().unwrap();
    let norm = clip_grad_norm(&mut grads, std::slice::from_ref(&x), 0.5).unwrap();
    // The report: the norms before clipping, averaged over chasers, (5 + 0.5 + 0.1) / 3.
    assert!((norm - 5.6 / 3.0).abs() < 1e-6, "{norm}");
    let g: Vec<f32> = grads
        .get(x.as_tensor())
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1()
        .unwrap();
    let want = [0.3, 0.4, 0.3, 0.4, 0.06, 0.08];
    for (a, b) in g.iter().zip(want) {
        assert!((a - b).abs() < 1e-6, "{g:?}");
    }
}

#[test]
fn soft_update_by_hand() {
    let dev = &Device::Cpu;
    let (from, to) = (VarMap::new(), VarMap::new());
    let var = |v: &[f32]| Var::from_tensor(&Tensor::new(v, dev).unwrap()).unwrap();
    from.data()
        .lock()
        .unwrap()
        .insert("w".into(), var(&[1.0, 2.0]));
    to.data()
        .lock()
        .unwrap()
        .insert("w".into(), var(&[3.0, 5.0]));
    // eq. 9 with tau = 0.1: 0.1 * 1 + 0.9 * 3 = 2.8, 0.1 * 2 + 0.9 * 5 = 4.7
    soft_update(&from, &to, 0.1).unwrap();
    let got: Vec<f32> = to.data().lock().unwrap()["w"]
        .as_tensor()
        .to_vec1()
        .unwrap();
    assert!(
        (got[0] - 2.8).abs() < 1e-6 && (got[1] - 4.7).abs() < 1e-6,
        "{got:?}"
    );
}

/// The one-pass soft update must give the bits of the three candle tensor operations every
/// earlier run made (`tau theta + (1 - tau) theta'`), on values whose products round, with -0
/// and denormals among them.
#[test]
fn soft_update_is_candles_tensor_ops_bit_for_bit() {
    let dev = &Device::Cpu;
    let mut rng = Rng::new(5);
    let mut a = vec![0f32; 500];
    let mut b = vec![0f32; 500];
    rng.fill_normal(&mut a, 3.0);
    rng.fill_normal(&mut b, 3.0);
    a[..4].copy_from_slice(&[-0.0, 1e-40, -1e-39, f32::MIN_POSITIVE]);
    b[..4].copy_from_slice(&[-0.0, -1e-40, 0.0, -f32::MIN_POSITIVE]);
    for tau in [0.01, 0.1, 0.5] {
        let (from, to) = (VarMap::new(), VarMap::new());
        let var = |v: &[f32]| Var::from_tensor(&Tensor::new(v, dev).unwrap()).unwrap();
        from.data().lock().unwrap().insert("w".into(), var(&a));
        to.data().lock().unwrap().insert("w".into(), var(&b));
        soft_update(&from, &to, tau).unwrap();
        let got: Vec<f32> = to.data().lock().unwrap()["w"]
            .as_tensor()
            .to_vec1()
            .unwrap();
        let (ta, tb) = (
            Tensor::new(&a[..], dev).unwrap(),
            Tensor::new(&b[..], dev).unwrap(),
        );
        let want: Vec<f32> = ((ta * tau).unwrap() + (tb * (1.0 - tau)).unwrap())
            .unwrap()
            .to_vec1()
            .unwrap();
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&got), bits(&want), "tau {tau}");
    }
}

/// A config that trains a few episodes with updates from early on.
fn quick(algorithm: Algorithm, episodes: usize) -> Config {
    let mut cfg = Config::preset("touch").unwrap();
    cfg.train.algorithm = algorithm;
    cfg.train.episodes = episodes;
    cfg.train.batch_size = 32;
    cfg.train.learning_starts = 64;
    cfg.train.update_every = 10;
    cfg
}

#[test]
fn emotion_columns_obey_eqs_10_to_14_row_by_row() {
    let cfg = quick(Algorithm::MaddpgE, 25);
    let e = cfg.emotion;
    let mut tr = Trainer::new(cfg).unwrap();
    while !tr.finished() {
        tr.run(100).unwrap();
    }
    let rows = tr.take_rows();
    assert_eq!(rows.len(), 25);
    let mut h_prev = 0.0;
    for r in &rows {
        // eq. 11 with r_joy = 10, r_fear = -2
        let h_change = e.phi * r.k_joy as f64 * 10.0
            + e.delta * r.k_fear as f64 * -2.0
            + e.omega * r.k_sad as f64 * r.r_sad;
        assert!(
            (r.h_change - h_change).abs() < 1e-9,
            "episode {}",
            r.episode
        );
        assert!((r.h - (h_prev + h_change)).abs() < 1e-9); // eq. 10
        assert_eq!(r.e, u8::from(r.h > h_prev)); // eq. 12
        let rho = if r.h.abs() < e.zero_eps {
            1.0
        } else {
            h_prev / r.h
        };
        let rho = rho.clamp(e.rho_min, e.rho_max);
        let c = if r.e == 1 { e.k * rho.exp() } else { rho }; // eq. 14
        assert!(
            (r.c - c).abs() < 1e-9,
            "episode {}: C {} vs {c}",
            r.episode,
            r.c
        );
        assert_eq!(r.k_joy + r.k_sad, 3);
        assert_eq!(r.score > 0.0, r.k_joy > 0);
        // eq. 13: the intrinsic part is the difference between the two returns.
        assert!((r.return_total - r.return_ext - r.intrinsic_mean * r.steps as f64).abs() < 1e-6);
        h_prev = r.h;
    }
    assert!(
        rows.iter().any(|r| r.critic_loss.is_finite()),
        "updates ran"
    );
}

#[test]
fn smoke_training_of_every_algorithm() {
    for alg in [Algorithm::Maddpg, Algorithm::MaddpgIcm, Algorithm::MaddpgE] {
        let mut tr = Trainer::new(quick(alg, 6)).unwrap();
        let mut steps = 0;
        while !tr.finished() {
            steps += tr.run(50).unwrap();
        }
        let rows = tr.take_rows();
        assert_eq!(rows.len(), 6);
        assert_eq!(steps, rows.iter().map(|r| r.steps).sum::<usize>());
        assert!(tr.updates() > 0);
        let last = rows.last().unwrap();
        assert!(last.critic_loss.is_finite() && last.actor_loss.is_finite());
        assert_eq!(last.icm_loss.is_finite(), alg == Algorithm::MaddpgIcm);
        if alg == Algorithm::Maddpg {
            assert!(rows.iter().all(|r| r.return_total == r.return_ext));
        }
    }
}

/// The map's control arm (`reward.env_gain = 2` on MADDPG) is MADDPG-E with C = 1: with phi,
/// delta and omega 0, H stays 0, so E = 0 and rho = 1 (the zero guard), and eq. 14 gives C = 1
/// in every episode; under `causal` timing both store each step at once, so they learn the same
/// weights from the same -c d + 2 r_e. With gain 1, MADDPG learns something else.
#[test]
fn the_control_arm_is_maddpg_e_with_c_equal_to_one() {
    let train = |alg: Algorithm, gain: f64| {
        let mut cfg = quick(alg, 12);
        cfg.reward.env_gain = gain;
        cfg.emotion.timing = maddpg_e::config::Timing::Causal;
        (cfg.emotion.phi, cfg.emotion.delta, cfg.emotion.omega) = (0.0, 0.0, 0.0);
        let mut tr = Trainer::new(cfg).unwrap();
        while !tr.finished() {
            tr.run(100).unwrap();
        }
        let rows = tr.take_rows();
        assert!(tr.updates() > 0);
        (actions_of(&tr), rows)
    };
    let (e_acts, e_rows) = train(Algorithm::MaddpgE, 1.0);
    assert!(
        e_rows.iter().all(|r| r.c == 1.0 && r.e == 0),
        "C = 1 throughout"
    );
    let (control, c_rows) = train(Algorithm::Maddpg, 2.0);
    assert_eq!(e_acts, control);
    let scores = |rows: &[maddpg_e::metrics::MetricRow]| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.score, r.return_ext)).collect()
    };
    assert_eq!(scores(&e_rows), scores(&c_rows));
    let (plain, _) = train(Algorithm::Maddpg, 1.0);
    assert_ne!(plain, control, "env_gain changes what MADDPG learns");
}

fn actions_of(tr: &Trainer) -> Vec<f32> {
    let ev = tr.evaluate(1, 9, true).unwrap();
    let mut obs = vec![0.25f32; OBS];
    obs[0] = -0.5;
    let mut acts = tr.agents.act(&obs).unwrap();
    acts.extend(ev.frames);
    acts
}

#[test]
fn checkpoint_round_trip_gives_identical_actions() {
    let mut a = Trainer::new(quick(Algorithm::MaddpgIcm, 4)).unwrap();
    while !a.finished() {
        a.run(100).unwrap();
    }
    let bytes = a.save_checkpoint().unwrap();
    let mut other = quick(Algorithm::MaddpgIcm, 4);
    other.train.seed = 99;
    let mut b = Trainer::new(other).unwrap();
    assert_ne!(actions_of(&a), actions_of(&b));
    b.load_checkpoint(&bytes).unwrap();
    assert_eq!(actions_of(&a), actions_of(&b));
    let cfg = maddpg_e::checkpoint::read_config(&bytes).unwrap();
    assert_eq!(cfg.train.algorithm, Algorithm::MaddpgIcm);
}

#[test]
fn corrupt_or_mismatched_checkpoints_are_refused_and_change_nothing() {
    let a = Trainer::new(quick(Algorithm::MaddpgE, 1)).unwrap();
    let bytes = a.save_checkpoint().unwrap();
    let mut b = Trainer::new({
        let mut c = quick(Algorithm::MaddpgE, 1);
        c.train.seed = 5;
        c
    })
    .unwrap();
    let before = actions_of(&b);
    let refuse = |b: &mut Trainer, bytes: &[u8], needle: &str| {
        let err = b.load_checkpoint(bytes).unwrap_err().to_string();
        assert!(err.contains(needle), "{err:?} lacks {needle:?}");
    };
    refuse(&mut b, b"not a checkpoint at all", "bad checkpoint");
    refuse(&mut b, &bytes[..bytes.len() / 2], "bad checkpoint");
    refuse(&mut b, &[], "bad checkpoint");
    // A bigger network: shapes differ.
    let mut wide = quick(Algorithm::MaddpgE, 1);
    wide.train.hidden = 32;
    let wide = Trainer::new(wide).unwrap().save_checkpoint().unwrap();
    refuse(&mut b, &wide, "shape");
    // Another algorithm's extra tensors.
    let icm = Trainer::new(quick(Algorithm::MaddpgIcm, 1))
        .unwrap()
        .save_checkpoint()
        .unwrap();
    refuse(&mut b, &icm, "unexpected tensor icm.");
    // And the other way round: tensors missing.
    let mut c = Trainer::new(quick(Algorithm::MaddpgIcm, 1)).unwrap();
    assert!(c
        .load_checkpoint(&bytes)
        .unwrap_err()
        .to_string()
        .contains("missing tensor icm."));
    // A flipped byte in the tensor data keeps the header valid: the load succeeds only with
    // the right shapes, so corrupt the header instead.
    let mut bad = bytes.clone();
    bad[10] ^= 0xff;
    refuse(&mut b, &bad, "bad checkpoint");
    assert_eq!(
        before,
        actions_of(&b),
        "a refused load left the model as it was"
    );
}

/// `maddpg_e::adam::Adam` must step exactly as candle's `AdamW` with `weight_decay: 0` (the
/// optimizer every earlier run used), bit for bit, and change its learning rate the same way.
#[test]
fn our_adam_steps_as_candle_adamw_bit_for_bit() {
    use candle_nn::{AdamW, Optimizer, ParamsAdamW};
    use maddpg_e::adam::Adam;
    let mut rng = Rng::new(11);
    let mut init = vec![0f32; 3 * 7];
    rng.fill_uniform(&mut init, 1.0);
    let make = || {
        Var::from_tensor(&Tensor::from_vec(init.clone(), (3, 7), &Device::Cpu).unwrap()).unwrap()
    };
    let (a, b) = (make(), make());
    let mut ours = Adam::new(vec![a.clone()], 0.01).unwrap();
    let params = ParamsAdamW {
        lr: 0.01,
        weight_decay: 0.0,
        ..ParamsAdamW::default()
    };
    let mut theirs = AdamW::new(vec![b.clone()], params).unwrap();
    for step in 0..20 {
        if step == 10 {
            ours.set_learning_rate(1e-3);
            theirs.set_learning_rate(1e-3);
        }
        let mut target = vec![0f32; 3 * 7];
        rng.fill_normal(&mut target, 1.0);
        let t = Tensor::from_vec(target, (3, 7), &Device::Cpu).unwrap();
        let loss = |w: &Var| {
            (w.as_tensor() - &t)
                .unwrap()
                .sqr()
                .unwrap()
                .sum_all()
                .unwrap()
        };
        ours.step(&loss(&a).backward().unwrap()).unwrap();
        theirs.step(&loss(&b).backward().unwrap()).unwrap();
        let (x, y): (Vec<f32>, Vec<f32>) = (
            a.as_tensor().flatten_all().unwrap().to_vec1().unwrap(),
            b.as_tensor().flatten_all().unwrap().to_vec1().unwrap(),
        );
        assert_eq!(
            x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            y.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            "step {step}"
        );
    }
    assert_eq!(ours.steps(), 20);
}

/// A trainer restored from a snapshot of another algorithm's trainer, or from a cut file, is
/// refused with an error, never a panic.
#[test]
fn corrupt_and_foreign_snapshots_are_refused() {
    let mut cfg = Config::preset("touch").unwrap();
    cfg.train.episodes = 3;
    cfg.train.algorithm = Algorithm::MaddpgIcm;
    let mut tr = Trainer::new(cfg).unwrap();
    assert!(
        tr.snapshot().is_err(),
        "no snapshot before an episode has ended"
    );
    tr.run_episode().unwrap();
    let bytes = tr.snapshot().unwrap();
    assert!(Trainer::restore(&bytes[..bytes.len() / 2]).is_err());
    assert!(Trainer::restore(b"not a snapshot").is_err());
    let model = tr.save_checkpoint().unwrap();
    let err = Trainer::restore(&model).err().unwrap().to_string();
    assert!(err.contains("format"), "{err}");
    let restored = Trainer::restore(&bytes).unwrap();
    assert_eq!(restored.episodes_done(), 1);
    assert_eq!(restored.total_steps(), tr.total_steps());
}

#[test]
fn demonstration_episodes_are_the_encircling_scripts() {
    // `train.demo_episodes = 10` on `fixed1` with no noise and no updates: the first ten
    // episodes are the encircling script's (which contains the target there in 99.9 % of
    // episodes, README), the next ten the untrained actors'.
    let mut cfg = Config::default();
    cfg.train.episodes = 20;
    cfg.train.demo_episodes = 10;
    cfg.train.noise_start = 0.0;
    cfg.train.noise_end = 0.0;
    cfg.train.learning_starts = 1_000_000;
    let mut tr = Trainer::new(cfg).unwrap();
    while !tr.finished() {
        tr.run(500).unwrap();
    }
    let rows = tr.take_rows();
    let caught = |rs: &[maddpg_e::metrics::MetricRow]| rs.iter().filter(|r| r.score > 0.0).count();
    assert!(
        caught(&rows[..10]) >= 9,
        "the script catches: {}",
        caught(&rows[..10])
    );
    assert!(
        caught(&rows[10..]) <= 1,
        "the actors do not: {}",
        caught(&rows[10..])
    );
    let err = Config::default()
        .set("train.demo_episodes=40000")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("train.demo_episodes = 40000 is outside [0, 30000]"),
        "{err}"
    );
}
