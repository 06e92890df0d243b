//! Issue 29's ladder, rung (ii) at a reduced scale: eq. 4 with the `paper` preset's interface (the
//! chaser's own frame and the target's bearing), a random-walk target and MPE's touch test on
//! random starts. Plain MADDPG on rewards alone must beat the chasers that stand still by a wide
//! margin; with SPEC's world-frame offsets it did not (docs/TUNING.md, "The interface ladder"),
//! so this fails if the interface or the learner regresses.
#![cfg(not(target_arch = "wasm32"))]

use maddpg_e::config::{Algorithm, Config, Criterion, Start, TargetBehaviour};
use maddpg_e::evaluate::evaluate;
use maddpg_e::scripted::Policy;
use maddpg_e::trainer::Trainer;

/// Episodes of the smoke run.
const EPISODES: usize = 3_000;

/// Rung (ii) of the `paper` preset, at a tab's batch and update ratio.
fn rung_ii(episodes: usize, seed: u64) -> Config {
    let mut cfg = Config::preset("paper").unwrap();
    cfg.task.start = Start::Random;
    cfg.task.target = TargetBehaviour::Random;
    cfg.task.criterion = Criterion::Touch;
    let t = &mut cfg.train;
    t.algorithm = Algorithm::Maddpg;
    t.seed = seed;
    t.episodes = episodes;
    t.batch_size = 256;
    t.replay_capacity = 100_000;
    t.update_every = 25;
    t.learning_starts = 2_560;
    cfg
}

#[test]
fn rung_ii_is_learned_on_rewards_alone() {
    let cfg = rung_ii(EPISODES, 1);
    let still = evaluate(&cfg, 200, 7, false, |sc, _| Ok(Policy::Still.actions(sc))).unwrap();
    let mut tr = Trainer::new(cfg).unwrap();
    while !tr.finished() {
        tr.run(1_000).unwrap();
    }
    let greedy = tr.evaluate(200, 7, false).unwrap();
    let (learned, standing) = (greedy.success_rate(), still.success_rate());
    // The random walk runs into standing chasers about half the time; a team that chases
    // touches it in nearly every episode.
    assert!(
        learned >= standing + 0.2,
        "greedy success {learned} after {EPISODES} episodes, the chasers standing still {standing}"
    );
}
