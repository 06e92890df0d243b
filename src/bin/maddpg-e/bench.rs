//! `bench --only update` and `bench --only env`: one part of the training benchmark alone, with
//! its own knobs (the batch, the engine; the dynamics).

use std::time::Instant;

use maddpg_e::config::{Config, Dynamics};
use maddpg_e::rng::Rng;
use maddpg_e::scenario::Scenario;
use maddpg_e::Error;

/// Update rounds per second at `batch`, on a buffer of random transitions (the training
/// benchmark's part, `experiments/bench.rs`).
pub fn bench_update(batch: usize, rounds: usize, engine: &str) -> Result<(), Error> {
    use maddpg_e::experiments::bench::{random_replay, time_updates};
    let cfg = Config::default().set(&format!("train.engine={engine}"))?;
    if batch == 0 || rounds == 0 {
        return Err(Error::Input(format!(
            "--batch = {batch}, --rounds = {rounds}: both must be at least 1"
        )));
    }
    let mut rng = Rng::new(1);
    let mut agents = maddpg_e::maddpg::Maddpg::new(&cfg.train, cfg.team(), &mut rng)?;
    let rb = random_replay(&mut rng, 10_000, cfg.team());
    let t0 = Instant::now();
    let clock = move || t0.elapsed().as_secs_f64();
    let secs = time_updates(&mut agents, &rb, batch, rounds, &mut rng, &clock)?;
    println!(
        "{{\"batch\": {batch}, \"rounds\": {rounds}, \"engine\": \"{engine}\", \"seconds\": {secs:.3}, \"rounds_per_second\": {:.1}}}",
        rounds as f64 / secs
    );
    Ok(())
}

/// Steps the default task with random chaser actions, observing every step, and prints
/// steps per second.
pub fn bench_env(steps: u64, dynamics: &str, seed: u64) -> Result<(), Error> {
    let mut cfg = Config::default();
    cfg.world.dynamics = match dynamics {
        "paper" => Dynamics::Paper,
        "mpe" => Dynamics::Mpe,
        other => {
            return Err(Error::Input(format!(
                "--dynamics = {other} is not one of paper, mpe"
            )))
        }
    };
    cfg.task.start = maddpg_e::config::Start::Random;
    let mut rng = Rng::new(seed);
    let mut sc = Scenario::new(&cfg);
    let t0 = Instant::now();
    let clock = move || t0.elapsed().as_secs_f64();
    let (secs, checksum) =
        maddpg_e::experiments::bench::time_env(&mut sc, steps as usize, &mut rng, &clock);
    println!(
        "{{\"dynamics\": \"{dynamics}\", \"steps\": {steps}, \"seconds\": {secs:.4}, \"steps_per_second\": {:.0}, \"checksum\": {checksum:.3}}}",
        steps as f64 / secs
    );
    Ok(())
}
