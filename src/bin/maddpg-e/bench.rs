//! `maddpg-e bench`: the training benchmark, or one part of it alone with its own knobs
//! (`--only update`: the batch, the engine; `--only env`: the dynamics; `--only scaling`).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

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

#[derive(Args)]
pub struct BenchArgs {
    /// Print the results as one JSON object.
    #[arg(long)]
    json: bool,
    /// Multiplies every workload (1.0: a few seconds per part).
    #[arg(long, default_value_t = 1.0)]
    scale: f64,
    /// Also write the JSON to this file.
    #[arg(long)]
    out: Option<PathBuf>,
    /// One part alone, one JSON line: `update` (rounds/s at --batch over --rounds, on
    /// --engine), `env` (--steps environment steps of --dynamics, against MPE2's) or
    /// `scaling` (env steps/s, update rounds/s and act latency for 2 to 8 chasers, one
    /// line per count, at --scale).
    #[arg(long, value_name = "PART")]
    only: Option<String>,
    /// With --only update.
    #[arg(long, default_value_t = 1024)]
    batch: usize,
    /// With --only update.
    #[arg(long, default_value_t = 200)]
    rounds: usize,
    /// With --only update: fast or candle.
    #[arg(long, default_value = "fast")]
    engine: String,
    /// With --only env: steps to time.
    #[arg(long, default_value_t = 2_000_000)]
    steps: u64,
    /// With --only env: paper or mpe.
    #[arg(long, default_value = "paper")]
    dynamics: String,
    /// With --only env.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// `maddpg-e bench`.
pub fn run(args: BenchArgs) -> Result<i32, Error> {
    let BenchArgs {
        json,
        scale,
        out,
        only,
        batch,
        rounds,
        engine,
        steps,
        dynamics,
        seed,
    } = args;
    if !(scale.is_finite() && scale > 0.0 && scale <= 100.0) {
        return Err(Error::Input(format!(
            "--scale = {scale} is outside (0, 100]"
        )));
    }
    match only.as_deref() {
        None => {}
        Some("update") => return bench_update(batch, rounds, &engine).map(|_| 0),
        Some("env") => return bench_env(steps, &dynamics, seed).map(|_| 0),
        Some("scaling") => {
            let t0 = std::time::Instant::now();
            let clock = move || t0.elapsed().as_secs_f64();
            let counts: Vec<usize> = (2..=maddpg_e::world::MAX_CHASERS).collect();
            for row in maddpg_e::experiments::bench::scaling(&clock, scale, &counts)? {
                println!("{row}");
            }
            return Ok(0);
        }
        Some(other) => {
            return Err(Error::Input(format!(
                "--only = {other} is not one of update, env, scaling"
            )))
        }
    }
    let t0 = std::time::Instant::now();
    let clock = move || t0.elapsed().as_secs_f64();
    let mut v = maddpg_e::experiments::bench::run(&clock, scale)?;
    v["target"] = serde_json::json!("native");
    if let Some(path) = &out {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
        std::fs::write(path, v.to_string() + "\n")
            .map_err(|e| Error::Input(format!("cannot write --out {}: {e}", path.display())))?;
    }
    if json {
        println!("{v}");
    } else {
        let r = &v["update_rounds_per_s"];
        println!(
                "env {:.0} steps/s; update rounds/s {:.1} (batch 1024), {:.1} (batch 256); act {:.1} us; browser episode {:.1} ms; ICM bonus {:.1} us ({:.1} us on candle), update {:.1} ms ({:.1} ms on candle)",
                v["env_steps_per_s"].as_f64().unwrap_or(f64::NAN),
                r["1024"].as_f64().unwrap_or(f64::NAN),
                r["256"].as_f64().unwrap_or(f64::NAN),
                v["act_us"].as_f64().unwrap_or(f64::NAN),
                v["episode_ms"].as_f64().unwrap_or(f64::NAN),
                v["icm_bonus_us"].as_f64().unwrap_or(f64::NAN),
                v["icm_bonus_candle_us"].as_f64().unwrap_or(f64::NAN),
                v["icm_update_ms"].as_f64().unwrap_or(f64::NAN),
                v["icm_update_candle_ms"].as_f64().unwrap_or(f64::NAN),
            );
    }
    Ok(0)
}
