//! The training benchmark, one workload for every build: the same code runs natively
//! (`maddpg-e bench --json`) and compiled to wasm under Node (`bench_json` on the wasm side), so
//! their numbers compare. It times the learners' real update, not a copy.
//!
//! | key | what |
//! |---|---|
//! | `env_steps_per_s` | full environment steps (evading target, rewards, observations), random chaser actions |
//! | `update_rounds_per_s` | `{"1024": .., "256": ..}`: critics, actors and targets of all chasers, random batches |
//! | `act_us` | one action for each of the three chasers (batch 1), microseconds |
//! | `episode_ms` | one training episode of the `touch` preset (the `browser` preset until the task issue, kept for comparable numbers) after the warm-up, updates included |
//! | `icm_bonus_us` | MADDPG-ICM's curiosity bonus of one step for the three chasers (fast engine), microseconds |
//! | `icm_bonus_candle_us` | the same on candle (`train.icm.fast = false`), microseconds |
//! | `icm_update_ms` | one update of the three curiosity modules at batch 1024 (fast engine), milliseconds |
//! | `icm_update_candle_ms` | the same on candle, milliseconds |
//! | `update_gflops` | GFLOP/s the update round reaches at batch 1024 (its matmul FLOPs, [`roofline`](crate::experiments::roofline), times its rate) |
//! | `matmul_gflops` | `{"forward": .., "weight_gradient": .., "input_gradient": ..}`: GFLOP/s of the build's matrix product alone on a hidden layer's three products at batch 1024 ([`roofline::matmul_gflops`](crate::experiments::roofline::matmul_gflops)) |
//! | `peak_gflops` | the core's f32 multiply-add peak, measured in the same run by a microbenchmark ([`roofline::fma_peak_gflops`](crate::experiments::roofline::fma_peak_gflops); in wasm SIMD128's, as the product kernel's step) |
//! | `roofline` | one round's GFLOP, its fraction of the peak, the peak's kernel and the build's product kernel (`gemm`, `simd128`, or `simd128-relaxed` in the opt-in relaxed package) |
//!
//! The clock is passed in (wasm32 has no `std::time::Instant`); `scale` multiplies every
//! workload (1.0: a few seconds per part natively).
//!
//! ```
//! use maddpg_e::experiments::bench::{run, KEYS};
//! let t0 = std::time::Instant::now();
//! let clock = move || t0.elapsed().as_secs_f64();
//! let v = run(&clock, 0.002).unwrap();
//! for k in KEYS { assert!(v.get(k).is_some(), "{k}"); }
//! ```

use serde_json::{json, Value};

use crate::config::{Config, Start};
use crate::env::obs::{obs_dim, observe};
use crate::env::scenario::Scenario;
use crate::env::world::Team;
use crate::error::Result;
use crate::learn::icm::Icm;
use crate::learn::maddpg::Maddpg;
use crate::learn::replay::{Replay, Transition};
use crate::learn::trainer::Trainer;
use crate::rng::Rng;

/// The keys every benchmark file holds.
pub const KEYS: [&str; 11] = [
    "env_steps_per_s",
    "update_rounds_per_s",
    "act_us",
    "episode_ms",
    "icm_bonus_us",
    "icm_bonus_candle_us",
    "icm_update_ms",
    "icm_update_candle_ms",
    "update_gflops",
    "matmul_gflops",
    "peak_gflops",
];

/// The batch sizes whose update rounds are timed.
pub const BATCHES: [usize; 2] = [1024, 256];

fn at_least(x: f64, min: usize) -> usize {
    (x.round() as usize).max(min)
}

/// A buffer of `n` transitions of `team`'s chasers, of uniform random numbers in [-1, 1].
pub fn random_replay(rng: &mut Rng, n: usize, team: Team) -> Replay {
    let mut rb = Replay::new(n, team);
    let c = team.chasers;
    let (mut o, mut a, mut r, mut x) = (
        vec![0f32; c * obs_dim(team)],
        vec![0f32; c * 2],
        vec![0f32; c],
        vec![0f32; c * obs_dim(team)],
    );
    for _ in 0..n {
        rng.fill_uniform(&mut o, 1.0);
        rng.fill_uniform(&mut a, 1.0);
        rng.fill_uniform(&mut r, 1.0);
        rng.fill_uniform(&mut x, 1.0);
        rb.push(&Transition {
            obs: &o,
            act: &a,
            rew: &r,
            next_obs: &x,
            terminated: false,
        });
    }
    rb
}

/// Seconds that `steps` environment steps of `sc` take (from a reset, uniform random chaser
/// actions, every step observed, a new episode whenever one ends), and a checksum of what they
/// computed, so that none of it can be optimised away.
pub fn time_env(
    sc: &mut Scenario,
    steps: usize,
    rng: &mut Rng,
    clock: &dyn Fn() -> f64,
) -> (f64, f64) {
    sc.reset(rng);
    let team = sc.cfg.team();
    let mut obs = vec![0.0f32; team.chasers * obs_dim(team)];
    let mut a = vec![[0.0; 2]; team.chasers];
    let mut checksum = 0.0f64;
    let t0 = clock();
    for _ in 0..steps {
        for x in &mut a {
            *x = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
        }
        let out = sc.step(&a, None, rng);
        observe(sc, &mut obs);
        checksum += out.rewards[0].extrinsic() + obs[3] as f64;
        if out.terminated || out.truncated {
            sc.reset(rng);
        }
    }
    (clock() - t0, checksum)
}

/// Seconds that `rounds` update rounds at `batch` take, after one warm-up round.
pub fn time_updates(
    agents: &mut Maddpg,
    rb: &Replay,
    batch: usize,
    rounds: usize,
    rng: &mut Rng,
    clock: &dyn Fn() -> f64,
) -> Result<f64> {
    let b = rb.sample(batch, rng);
    agents.update_round(&b)?;
    let t0 = clock();
    for _ in 0..rounds {
        let b = rb.sample(batch, rng);
        agents.update_round(&b)?;
    }
    Ok(clock() - t0)
}

/// On fresh learners for `cfg`'s world and random transitions: update rounds/s at each of
/// [`BATCHES`] (`rounds` rounds at batch 1024, proportionally more at smaller batches) and the
/// actors' latency in us over `calls` calls; returns both and the transitions.
fn time_learners(
    cfg: &Config,
    rounds: f64,
    calls: f64,
    rng: &mut Rng,
    clock: &dyn Fn() -> f64,
) -> Result<(serde_json::Map<String, Value>, f64, Replay)> {
    let team = cfg.team();
    let mut agents = Maddpg::new(&cfg.train, team, rng)?;
    let rb = random_replay(rng, 10_000, team);
    let mut rates = serde_json::Map::new();
    for batch in BATCHES {
        let k = at_least(rounds * 1024.0 / batch as f64, 2);
        let secs = time_updates(&mut agents, &rb, batch, k, rng, clock)?;
        rates.insert(batch.to_string(), json!(k as f64 / secs.max(1e-9)));
    }
    let o = rb.sample(1, rng).obs;
    let calls = at_least(calls, 10);
    let t0 = clock();
    for _ in 0..calls {
        agents.act(&o)?;
    }
    Ok((rates, (clock() - t0) * 1e6 / calls as f64, rb))
}

/// How the training cost grows with the team: for each count of chasers (2 obstacles, random
/// starts) the environment's steps/s, the update rounds/s at each of [`BATCHES`] and the
/// actors' latency, one JSON object per count (`chasers`, `obs_dim`, `env_steps_per_s`,
/// `update_rounds_per_s`, `act_us`).
pub fn scaling(clock: &dyn Fn() -> f64, scale: f64, chasers: &[usize]) -> Result<Vec<Value>> {
    let mut out = Vec::new();
    for &n in chasers {
        let mut cfg = Config::default();
        cfg.task.start = Start::Random;
        cfg.world.chasers = n;
        cfg.validate()?;
        let mut rng = Rng::new(1);
        let team = cfg.team();
        let mut sc = Scenario::new(&cfg);
        let steps = at_least(1_000_000.0 * scale, 1000);
        let (secs, _) = time_env(&mut sc, steps, &mut rng, clock);
        let (rounds, act_us, _) =
            time_learners(&cfg, 50.0 * scale, 10_000.0 * scale, &mut rng, clock)?;
        out.push(json!({
            "chasers": n,
            "obs_dim": crate::env::obs::obs_dim(team),
            "env_steps_per_s": steps as f64 / secs.max(1e-9),
            "update_rounds_per_s": rounds,
            "act_us": act_us,
        }));
    }
    Ok(out)
}

/// Runs every part; `clock()` returns seconds.
pub fn run(clock: &dyn Fn() -> f64, scale: f64) -> Result<Value> {
    let mut rng = Rng::new(1);
    let cfg = Config::default();

    // Environment steps.
    let mut ecfg = cfg.clone();
    ecfg.task.start = Start::Random;
    let mut sc = Scenario::new(&ecfg);
    let steps = at_least(2_000_000.0 * scale, 1000);
    let (secs, _) = time_env(&mut sc, steps, &mut rng, clock);
    let env_steps_per_s = steps as f64 / secs.max(1e-9);

    // Update rounds on random transitions, and the actors' latency.
    let team = cfg.team();
    let (rounds, act_us, rb) =
        time_learners(&cfg, 100.0 * scale, 20_000.0 * scale, &mut rng, clock)?;
    let calls = at_least(20_000.0 * scale, 10);
    // The roofline: what the round at batch 1024 achieves against the core's measured peak.
    let round_flops =
        crate::experiments::roofline::update_round_flops(team, cfg.train.hidden, 1024);
    let update_gflops = round_flops * rounds["1024"].as_f64().unwrap_or(0.0) / 1e9;
    let peak_gflops =
        crate::experiments::roofline::fma_peak_gflops(clock, (1.0 * scale).max(0.02), 5);
    let matmul_gflops: serde_json::Map<String, Value> =
        crate::experiments::roofline::matmul_gflops(clock, 1024, (0.3 * scale).max(0.001))
            .into_iter()
            .map(|(k, v)| (k.to_string(), json!(v)))
            .collect();

    // The curiosity bonus of one step, computed at every environment step of MADDPG-ICM.
    let mut icm = Icm::new(&cfg.train.icm, team, true, &mut rng)?;
    let b = rb.sample(1, &mut rng);
    let time_bonus = |bonus: &dyn Fn() -> Result<Vec<f32>>| -> Result<f64> {
        let t0 = clock();
        for _ in 0..calls {
            bonus()?;
        }
        Ok((clock() - t0) * 1e6 / calls as f64)
    };
    let icm_bonus_us = time_bonus(&|| icm.bonus_fast(&b.obs, &b.act, &b.next_obs))?;
    let icm_bonus_candle_us = time_bonus(&|| icm.bonus_candle(&b.obs, &b.act, &b.next_obs))?;
    let updates = at_least(50.0 * scale, 2);
    let batch = rb.sample(1024, &mut rng);
    let mut time_update = |fast: bool| -> Result<f64> {
        let t0 = clock();
        for _ in 0..updates {
            match fast {
                true => icm.update_fast(&batch, cfg.train.grad_clip)?,
                false => icm.update_candle(&batch, cfg.train.grad_clip)?,
            };
        }
        Ok((clock() - t0) * 1e3 / updates as f64)
    };
    let icm_update_ms = time_update(true)?;
    let icm_update_candle_ms = time_update(false)?;

    // One training episode of the `touch` preset, past the warm-up, updates included.
    let mut bcfg = Config::preset("touch")?;
    bcfg.train.episodes = 1_000_000;
    let mut tr = Trainer::new(bcfg)?;
    while tr.updates() == 0 {
        tr.run_episode()?;
    }
    let episodes = at_least(40.0 * scale, 1);
    let t0 = clock();
    for _ in 0..episodes {
        tr.run_episode()?;
    }
    let episode_ms = (clock() - t0) * 1e3 / episodes as f64;

    Ok(json!({
        "env_steps_per_s": env_steps_per_s,
        "update_rounds_per_s": rounds,
        "act_us": act_us,
        "episode_ms": episode_ms,
        "icm_bonus_us": icm_bonus_us,
        "icm_bonus_candle_us": icm_bonus_candle_us,
        "icm_update_ms": icm_update_ms,
        "icm_update_candle_ms": icm_update_candle_ms,
        "update_gflops": update_gflops,
        "matmul_gflops": matmul_gflops,
        "peak_gflops": peak_gflops,
        "roofline": {
            "update_gflop_per_round": round_flops / 1e9,
            "fraction_of_peak": update_gflops / peak_gflops.max(1e-9),
            "peak_kernel": crate::experiments::roofline::peak_kernel(),
            "product_kernel": crate::learn::matmul::kernel_name(),
        },
        "workload": { "env_steps": steps, "act_calls": calls, "episodes": episodes, "scale": scale },
    }))
}
