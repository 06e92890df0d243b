//! Issue 29's ladder, rung (ii) at a reduced scale: eq. 4 with the `paper` preset's interface (the
//! chaser's own frame and the target's bearing), a random-walk target and MPE's touch test on
//! random starts. Plain MADDPG on rewards alone must beat the chasers that stand still by a wide
//! margin; with SPEC's world-frame offsets it did not (docs/TUNING.md, "The interface ladder"),
//! so this fails if the interface or the learner regresses. And the half of fact (b) that holds.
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

/// Greedy success over 200 episodes (seed 7) of the actors trained on `cfg` to its last episode,
/// and of the scripted team `script` on the same task.
fn learned_and_scripted(cfg: Config, script: Policy) -> (f64, f64) {
    let scripted = evaluate(&cfg, 200, 7, false, |sc, _| Ok(script.actions(sc))).unwrap();
    let mut tr = Trainer::new(cfg).unwrap();
    while !tr.finished() {
        tr.run(1_000).unwrap();
    }
    let learned = tr.evaluate(200, 7, false).unwrap();
    (learned.success_rate(), scripted.success_rate())
}

#[test]
fn rung_ii_is_learned_on_rewards_alone() {
    let (learned, standing) = learned_and_scripted(rung_ii(EPISODES, 1), Policy::Still);
    // The random walk runs into standing chasers about half the time; a team that chases
    // touches it in nearly every episode.
    assert!(
        learned >= standing + 0.2,
        "greedy success {learned} after {EPISODES} episodes, the chasers standing still {standing}"
    );
}

/// Issue 29's fact (b), the half that holds (docs/TUNING.md, "The calibration's facts"): on
/// `fixed1` the `browser` preset's plain MADDPG, on rewards alone, learns a team that beats the
/// naive one, all three chasers straight at the target (`greedy`, 20 % there over 300
/// episodes). The other half, that the lone chaser of `nearest` gets at most half the team's
/// success, fails on every start and is reported, not tested (TUNING.md: `nearest` 100 %).
/// 6,000 episodes and tuning seed 2 (greedy 100 % there, TUNING.md's 6,000-episode table): a
/// smoke test that fails when the task or the learner stops learning, not a reported result.
#[test]
fn learned_team_beats_the_naive_team_on_fixed1() {
    let mut cfg = Config::preset("browser").unwrap();
    cfg.task.start = Start::Fixed1;
    cfg.train.algorithm = Algorithm::Maddpg;
    cfg.train.seed = 2;
    cfg.train.episodes = 6_000;
    let (learned, greedy) = learned_and_scripted(cfg, Policy::Greedy);
    assert!(
        learned >= greedy + 0.3,
        "greedy success of the learned team {learned}, the naive team (`greedy`) {greedy}"
    );
}
