//! The hand-written MLP passes and update round (`train.engine = fast`) against the candle
//! path: forward values, gradients by candle's autograd, and whole update rounds. Runs natively
//! and under `wasm-pack test --node`.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use maddpg_e::config::TrainConfig;
use maddpg_e::fastmlp::{backward, forward, Layers, Scratch, View};
use maddpg_e::maddpg::Maddpg;
use maddpg_e::nets::{init_mlp, BatchedMlp};
use maddpg_e::replay::Batch;
use maddpg_e::rng::Rng;

/// Seeded random transitions with rewards in [-1, 1] and every fourth one terminal.
fn batch(size: usize, seed: u64) -> Batch {
    common::random_batch(size, seed, 4)
}

/// A tensor's values, flattened.
fn flat(t: &Tensor) -> Vec<f32> {
    t.flatten_all().unwrap().to_vec1().unwrap()
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * (1.0 + b.abs()),
        "{what}: fast {a} vs candle {b}"
    );
}

#[test]
fn forward_and_gradients_equal_candles_on_a_random_network() {
    // Three chasers' 7 -> 16 -> 16 -> 3 nets on 33 random rows; loss = sum(out * c).
    let dims = [7, 16, 16, 3];
    let vm = VarMap::new();
    init_mlp(&vm, "net", 3, &dims, &mut Rng::new(4)).unwrap();
    let vb = VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu);
    let net = BatchedMlp::new(vb.pp("net"), 3, &dims).unwrap();
    let rows = 33;
    let mut x = vec![0f32; 3 * rows * 7];
    let mut c = vec![0f32; 3 * rows * 3];
    let mut rng = Rng::new(5);
    rng.fill_uniform(&mut x, 2.0);
    rng.fill_uniform(&mut c, 1.0);
    let xt = Tensor::from_vec(x.clone(), (3, rows, 7), &Device::Cpu).unwrap();
    let xv = candle_core::Var::from_tensor(&xt).unwrap();
    let out = net.forward(xv.as_tensor()).unwrap();
    let ct = Tensor::from_vec(c.clone(), (3, rows, 3), &Device::Cpu).unwrap();
    let grads = (&out * &ct).unwrap().sum_all().unwrap().backward().unwrap();
    let want_out = flat(&out);
    let layers = Layers::read(&vm, "net", 3, &dims).unwrap();
    for i in 0..3 {
        let view = View {
            data: &x,
            offset: i * rows * 7,
            stride: 7,
        };
        let t = forward(&layers, i, view, rows, &mut Scratch::default());
        for (k, v) in t.output().iter().enumerate() {
            close(*v as f64, want_out[i * rows * 3 + k] as f64, 1e-5, "output");
        }
        let (g, d_in) = backward(
            &layers,
            view,
            &t,
            &c[i * rows * 3..(i + 1) * rows * 3],
            true,
            Some(0..7),
            &mut Scratch::default(),
        );
        let g = g.unwrap();
        for k in 0..3 {
            for (name, mine, size) in [
                ("weight", &g.w[k], dims[k] * dims[k + 1]),
                ("bias", &g.b[k], dims[k + 1]),
            ] {
                let var = vm.data().lock().unwrap()[&format!("net.l{k}.{name}")].clone();
                let want = flat(grads.get(var.as_tensor()).unwrap());
                for (a, b) in mine.iter().zip(&want[i * size..(i + 1) * size]) {
                    close(*a as f64, *b as f64, 1e-5, name);
                }
            }
        }
        let d_in = d_in.unwrap();
        let want_in = flat(grads.get(xv.as_tensor()).unwrap());
        for (a, b) in d_in.iter().zip(&want_in[i * rows * 7..(i + 1) * rows * 7]) {
            close(*a as f64, *b as f64, 1e-5, "input gradient");
        }
        // Some columns of the input gradient are those columns of the whole one, bit for bit;
        // in the relaxed build to rounding only: a column can be a fused lane in one product
        // and an unfused scalar tail in the other (column 4 here: the narrow path for three
        // columns, the tail after a block of four for seven).
        let ones = &c[i * rows * 3..(i + 1) * rows * 3];
        let (_, part) = backward(
            &layers,
            view,
            &t,
            ones,
            false,
            Some(2..5),
            &mut Scratch::default(),
        );
        let part = part.unwrap();
        assert_eq!(part.len(), rows * 3);
        for r in 0..rows {
            for j in 0..3 {
                let (a, b) = (part[r * 3 + j], d_in[r * 7 + 2 + j]);
                if maddpg_e::matmul::RELAXED {
                    close(a as f64, b as f64, 1e-6, "some input columns");
                } else {
                    assert_eq!(a.to_bits(), b.to_bits(), "row {r}");
                }
            }
        }
    }
}

#[test]
fn update_rounds_equal_candles() {
    // Two learners from the same seed, five rounds on the same batches: losses, diagnostics and
    // every parameter (targets and Adam's moments included) agree to float rounding. The learning
    // rate is small so that Adam's first steps (of size lr whatever the gradient) cannot turn a
    // rounding difference in a near-zero gradient into a visible one.
    let cfg = TrainConfig {
        actor_lr: 1e-6,
        critic_lr: 1e-6,
        ..TrainConfig::default()
    };
    let mut slow = Maddpg::new(&cfg, maddpg_e::world::Team::default(), &mut Rng::new(9)).unwrap();
    let mut fast = Maddpg::new(&cfg, maddpg_e::world::Team::default(), &mut Rng::new(9)).unwrap();
    for round in 0..5 {
        let b = batch(97, 20 + round);
        let (l1, l2) = (slow.update(&b).unwrap(), fast.update_fast(&b).unwrap());
        close(l2.critic, l1.critic, 1e-5, "critic loss");
        close(l2.actor, l1.actor, 1e-5, "actor loss");
        close(l2.q_mean, l1.q_mean, 1e-5, "q mean");
        close(l2.reward_abs, l1.reward_abs, 1e-6, "reward scale");
        close(l2.critic_grad, l1.critic_grad, 1e-4, "critic gradient norm");
        close(l2.actor_grad, l1.actor_grad, 1e-4, "actor gradient norm");
    }
    for ((name, a), (_, b)) in fast.named_vars().iter().zip(slow.named_vars()) {
        let (a, b) = (flat(a.as_tensor()), flat(b.as_tensor()));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-6, "{name}: {x} vs {y}");
        }
    }
    for (a, b) in fast
        .actor_opt
        .moments()
        .unwrap()
        .iter()
        .chain(&fast.critic_opt.moments().unwrap())
        .zip(
            slow.actor_opt
                .moments()
                .unwrap()
                .iter()
                .chain(&slow.critic_opt.moments().unwrap()),
        )
    {
        let (a, b) = (flat(a), flat(b));
        // Relative to the tensor's largest moment: a small gradient component that comes of
        // cancellation has a larger relative rounding error (seen under wasm: 8e-4 on 1.7e-7).
        let scale = b.iter().fold(0f32, |m, y| m.max(y.abs()));
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x - y).abs() <= 1e-4 * scale,
                "moment: {x} vs {y} (largest {scale})"
            );
        }
    }
}

#[test]
fn actions_equal_candles_and_follow_updates_and_loaded_weights() {
    use maddpg_e::config::{Config, Engine};
    use maddpg_e::trainer::Trainer;
    let fast_cfg = TrainConfig::default();
    let candle_cfg = TrainConfig {
        engine: Engine::Candle,
        ..TrainConfig::default()
    };
    let mut fast = Maddpg::new(
        &fast_cfg,
        maddpg_e::world::Team::default(),
        &mut Rng::new(3),
    )
    .unwrap();
    let mut slow = Maddpg::new(
        &candle_cfg,
        maddpg_e::world::Team::default(),
        &mut Rng::new(3),
    )
    .unwrap();
    let b = batch(64, 1);
    let obs = &b.obs[..common::OBS];
    let same = |f: &Maddpg, s: &Maddpg| {
        let (a, c) = (f.act(obs).unwrap(), s.act(obs).unwrap());
        assert_eq!(a.len(), 6);
        for (x, y) in a.iter().zip(&c) {
            assert!((x - y).abs() < 1e-6, "{a:?} vs {c:?}");
        }
    };
    same(&fast, &slow);
    // After an update the fast engine acts on the new weights, not on what it read before.
    fast.update_fast(&b).unwrap();
    slow.update(&b).unwrap();
    same(&fast, &slow);
    // A trainer that has acted, then loads another model's weights, acts as that model does.
    let mut cfg = Config::preset("touch").unwrap();
    cfg.train.seed = 1;
    let mut a = Trainer::new(cfg.clone()).unwrap();
    cfg.train.seed = 2;
    let b2 = Trainer::new(cfg).unwrap();
    let before = a.agents.act(obs).unwrap();
    a.load_checkpoint(&b2.save_checkpoint().unwrap()).unwrap();
    let after = a.agents.act(obs).unwrap();
    assert_ne!(before, after);
    assert_eq!(after, b2.agents.act(obs).unwrap());
}

#[test]
fn one_row_forward_equals_the_plain_loop_to_the_bit() {
    // Widths that are not multiples of the 32-output register block (the rest takes the plain
    // loop), inputs with zeros (skipped), and the ReLU written as a compare and select: the
    // acting path must give exactly what input-by-input accumulation gives, since committed
    // runs depend on it.
    let dims = [9, 70, 64, 2];
    let vm = VarMap::new();
    init_mlp(&vm, "net", 2, &dims, &mut Rng::new(8)).unwrap();
    let layers = Layers::read(&vm, "net", 2, &dims).unwrap();
    let mut x = vec![0f32; 2 * 9];
    Rng::new(9).fill_uniform(&mut x, 1.0);
    x[3] = 0.0;
    x[9 + 5] = -0.0;
    let mut s = Scratch::default();
    for chaser in 0..2 {
        let input = &x[chaser * 9..(chaser + 1) * 9];
        let mut a = input.to_vec();
        for k in 0..3 {
            let (din, dout) = (dims[k], dims[k + 1]);
            let w = &layers.w[k][chaser * din * dout..(chaser + 1) * din * dout];
            let b = &layers.b[k][chaser * dout..(chaser + 1) * dout];
            let mut z = vec![0f32; dout];
            for (i, ai) in a.iter().enumerate() {
                for (j, zj) in z.iter_mut().enumerate() {
                    *zj += ai * w[i * dout + j];
                }
            }
            for (zj, bj) in z.iter_mut().zip(b) {
                *zj += bj;
                if k < 2 && *zj < 0.0 {
                    *zj = 0.0;
                }
            }
            a = z;
        }
        let view = View {
            data: &x,
            offset: chaser * 9,
            stride: 9,
        };
        let t = forward(&layers, chaser, view, 1, &mut s);
        let got: Vec<u32> = t.output().iter().map(|v| v.to_bits()).collect();
        let want: Vec<u32> = a.iter().map(|v| v.to_bits()).collect();
        assert_eq!(got, want, "chaser {chaser}: {:?} vs {:?}", t.output(), a);
        s.recycle(t);
    }
}
