//! `train.noise_corr`: the chasers' exploration noise as an AR(1) process of spread sigma,
//! fresh at each episode's first step. Read back from the replay (stored action minus the
//! untrained actor's own, on runs that never update) and checked by its statistics: spread
//! sigma and lag-one correlation rho within episodes, for rho = 0 (SPEC 4's independent noise)
//! and rho = 0.9.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use maddpg_e::config::Config;
use maddpg_e::trainer::Trainer;

const SIGMA: f64 = 0.2;

/// The noise of every chaser's two action entries, episode by episode, step by step.
fn noise(rho: f64) -> Vec<Vec<[f64; 6]>> {
    let mut cfg = common::frozen_config(40, 1);
    cfg.train.noise_start = SIGMA;
    cfg.train.noise_end = SIGMA;
    cfg.train.noise_corr = rho;
    let mut t = Trainer::new(cfg).unwrap();
    let (episodes, records) = common::run_to_end(&mut t);
    // A record: obs [3 * 18] | act [3 * 2] | rew [3] | next_obs | terminated.
    let mut all = records.iter().map(|r| {
        let own = t.agents.act(&r[..54]).unwrap();
        std::array::from_fn(|k| (r[54 + k] - own[k]) as f64)
    });
    episodes
        .iter()
        .map(|&n| (0..n).map(|_| all.next().unwrap()).collect())
        .collect()
}

/// Spread and lag-one correlation of the noise within episodes (the untrained actors' actions
/// are small, so the clip at +-1 cuts hardly any).
fn stats(eps: &[Vec<[f64; 6]>]) -> (f64, f64) {
    let (mut ss, mut n, mut lag, mut m) = (0.0, 0.0, 0.0, 0.0);
    for ep in eps {
        for (s, x) in ep.iter().enumerate() {
            for k in 0..6 {
                ss += x[k] * x[k];
                n += 1.0;
                if s > 0 {
                    lag += x[k] * ep[s - 1][k];
                    m += 1.0;
                }
            }
        }
    }
    let var = ss / n;
    (var.sqrt(), lag / m / var)
}

#[test]
fn correlated_noise_keeps_sigma_and_correlates_steps_by_rho() {
    let white = noise(0.0);
    let (sd, r) = stats(&white);
    assert!((sd - SIGMA).abs() < 0.01, "spread {sd}");
    assert!(r.abs() < 0.05, "independent noise correlates {r}");
    let red = noise(0.9);
    let (sd, r) = stats(&red);
    eprintln!("rho 0.9: spread {sd}, lag-one correlation {r}");
    // A correlated series estimates its spread from fewer independent draws.
    assert!((sd - SIGMA).abs() < 0.03, "spread {sd}");
    assert!((r - 0.9).abs() < 0.05, "lag-one correlation {r}");
    // Fresh at each episode's first step: no memory of the last episode's noise.
    let firsts: Vec<f64> = red
        .windows(2)
        .flat_map(|w| {
            let last = w[0].last().unwrap();
            let first = w[1][0];
            (0..6).map(move |k| last[k] * first[k])
        })
        .collect();
    let c = firsts.iter().sum::<f64>() / firsts.len() as f64 / (SIGMA * SIGMA);
    assert!(c.abs() < 0.25, "episodes carry their noise over: {c}");
}

#[test]
fn noise_corr_outside_its_range_is_refused_in_words() {
    let mut cfg = Config::preset("touch").unwrap();
    cfg.train.noise_corr = 1.0;
    let err = cfg.validate().unwrap_err().to_string();
    assert!(
        err.contains("train.noise_corr = 1 is outside [0, 0.999]"),
        "{err}"
    );
}
