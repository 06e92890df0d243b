//! The learned target (`task.target = learned`, src/learn/prey.rs): MPE's good-agent reward against
//! hand-computed values, a short training run in which the prey learns and acts, resume from a
//! snapshot, and a clear error where no trained target exists. Runs natively and under
//! `wasm-pack test --node`.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glam::DVec2;
use maddpg_e::config::{Config, TargetBehaviour};
use maddpg_e::evaluate::{evaluate, evaluate_against};
use maddpg_e::maddpg::action_pairs;
use maddpg_e::prey::{observe_prey, prey_reward};

/// The prey's observation in the paper's world.
const PREY_OBS_DIM: usize = 15;
use maddpg_e::scenario::{Scenario, StartState};
use maddpg_e::trainer::Trainer;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn learned(episodes: usize) -> Config {
    let mut cfg = Config::preset("touch").unwrap();
    cfg.task.target = TargetBehaviour::Learned;
    cfg.train.episodes = episodes;
    cfg.train.learning_starts = 100;
    cfg.train.batch_size = 32;
    cfg
}

#[test]
fn reward_is_mpe_good_agents() {
    let cfg = learned(1);
    let mut sc = Scenario::new(&cfg);
    let obstacles = [v(0.0, 0.5), v(0.0, -0.5)];
    let place = |sc: &mut Scenario, target: DVec2, chasers: [DVec2; 3]| {
        let s = StartState {
            chasers: chasers.to_vec(),
            target,
            obstacles: obstacles.to_vec(),
        };
        sc.reset_to(&s, &[0.0; 4]);
    };
    // Inside 0.9, nobody within r_c + r_t = 0.125: nothing.
    place(
        &mut sc,
        v(0.5, 0.0),
        [v(-0.5, 0.0), v(-0.5, 0.5), v(-0.5, -0.5)],
    );
    assert_eq!(prey_reward(&sc), 0.0);
    // Two chasers touching (0.1 < 0.125), one not (0.2): -10 each.
    place(
        &mut sc,
        v(0.5, 0.0),
        [v(0.6, 0.0), v(0.5, 0.1), v(0.3, 0.0)],
    );
    assert_eq!(prey_reward(&sc), -20.0);
    // x = 0.95: 10 (0.95 - 0.9) = 0.5; y = -1.05: min(e^0.1, 10); one chaser touching.
    place(
        &mut sc,
        v(0.95, -1.05),
        [v(0.95, -0.95), v(-0.5, 0.5), v(-0.5, -0.5)],
    );
    let want = -10.0 - 0.5 - 0.1f64.exp();
    assert!(
        (prey_reward(&sc) - want).abs() < 1e-9,
        "{}",
        prey_reward(&sc)
    );
    // Its observation: heading, speed, own position, obstacles and chasers relative to it.
    let mut o = [0.0; PREY_OBS_DIM];
    observe_prey(&sc, &mut o);
    let want = [
        1.0, 0.0, 0.0, 0.95, -1.05, -0.95, 1.55, -0.95, 0.55, 0.0, 0.1, -1.45, 1.55, -1.45,
    ];
    for (k, w) in want.iter().enumerate() {
        assert!((o[k] as f64 - w).abs() < 1e-6, "field {k}: {} != {w}", o[k]);
    }
    assert!((o[14] as f64 - 0.55).abs() < 1e-6);
}

#[test]
fn prey_learns_acts_and_resumes() {
    let cfg = learned(6);
    let mut a = Trainer::new(cfg.clone()).unwrap();
    let start = a
        .prey
        .as_ref()
        .expect("a learned target has a learner")
        .named_vars();
    let before: Vec<Vec<f32>> = start
        .iter()
        .map(|(_, v)| v.as_tensor().flatten_all().unwrap().to_vec1().unwrap())
        .collect();
    a.run_episode().unwrap();
    a.run_episode().unwrap();
    let snap = a.snapshot().unwrap();
    let mut b = Trainer::restore(&snap).unwrap();
    while !a.finished() {
        a.run(64).unwrap();
    }
    while !b.finished() {
        b.run(64).unwrap();
    }
    assert!(a.updates() > 0);
    // Every prey parameter moved (its actor through its critic, its targets through tau).
    for ((name, v), old) in a.prey.as_ref().unwrap().named_vars().iter().zip(&before) {
        let now: Vec<f32> = v.as_tensor().flatten_all().unwrap().to_vec1().unwrap();
        assert_ne!(&now, old, "{name} did not change");
    }
    // The restored run continues exactly: same rows, same prey.
    let lines = |t: &mut Trainer| {
        t.take_rows()
            .iter()
            .map(|r| r.csv_line())
            .collect::<Vec<_>>()
    };
    assert_eq!(lines(&mut a)[2..], lines(&mut b)[..]);
    for ((n, x), (_, y)) in a.named_vars().iter().zip(b.named_vars().iter()) {
        let (x, y): (Vec<f32>, Vec<f32>) = (
            x.as_tensor().flatten_all().unwrap().to_vec1().unwrap(),
            y.as_tensor().flatten_all().unwrap().to_vec1().unwrap(),
        );
        assert_eq!(x, y, "{n} differs after the resume");
    }
    // The greedy evaluation plays the trained target's actor, without noise: the same frames
    // as an evaluation driven by hand from that actor, others than a target left without one.
    let chasers = |_: &Scenario, obs: &[f32]| Ok(action_pairs(&a.agents.act(obs)?));
    let prey = a.prey.as_ref().unwrap();
    let by_hand = evaluate_against(&cfg, 1, 3, true, chasers, |sc| {
        let mut o = [0.0; PREY_OBS_DIM];
        observe_prey(sc, &mut o);
        Ok(Some(prey.act(&o)?.map(|x| x as f64)))
    })
    .unwrap();
    let without = evaluate_against(&cfg, 1, 3, true, chasers, |_| Ok(None)).unwrap();
    let ev = a.evaluate(1, 3, true).unwrap();
    assert_eq!(ev.frames, by_hand.frames);
    assert_ne!(ev.frames, without.frames);
}

#[test]
fn scripted_evaluation_of_a_learned_target_is_a_clear_error() {
    let err = evaluate(&learned(1), 1, 1, false, |_, _| Ok(vec![[0.0, 0.0]; 3]))
        .unwrap_err()
        .to_string();
    assert!(err.contains("task.target = learned"), "{err}");
    assert!(err.contains("--model"), "{err}");
}
