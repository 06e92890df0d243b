//! `train.n_step`: the replay holds m-step returns, `sum_{k<m} gamma^k R(t+k)` with the
//! observation m steps on and `1 - gamma^(m-1) (1 - terminated)` in the `terminated` slot
//! (m = n, or the steps left in the episode). Checked against the one-step replay of the same
//! run (no updates, so both take the same steps), record by record, by hand.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use maddpg_e::config::{Algorithm, Config, Criterion, TargetBehaviour};
use maddpg_e::trainer::Trainer;

use common::OBS;
const ACT: usize = 3 * 2;

/// The replay's records and the episodes' lengths of a short run that never updates.
fn run(alg: Algorithm, n: usize) -> (Vec<Vec<f32>>, Vec<usize>, f64) {
    let mut cfg = common::frozen_config(40, 2);
    cfg.train.algorithm = alg;
    cfg.train.n_step = n;
    cfg.task.target = TargetBehaviour::Static;
    cfg.task.criterion = Criterion::Touch;
    let gamma = cfg.train.gamma;
    let (steps, records) = common::run_to_end(&mut Trainer::new(cfg).unwrap());
    (records, steps, gamma)
}

#[test]
fn n_step_records_are_the_one_step_records_summed_and_discounted() {
    let (one, steps, gamma) = run(Algorithm::Maddpg, 1);
    let (three, steps3, _) = run(Algorithm::Maddpg, 3);
    assert_eq!(steps, steps3, "the runs took other steps");
    assert_eq!(one.len(), three.len());
    let rew = OBS + ACT;
    let next = rew + 3;
    let slot = next + OBS;
    let mut start = 0;
    let mut ended = 0;
    for &len in &steps {
        let ep = &one[start..start + len];
        ended += (ep[len - 1][slot] == 1.0) as usize;
        for t in 0..len {
            let m = 3.min(len - t);
            let (got, last) = (&three[start + t], &ep[t + m - 1]);
            assert_eq!(got[..rew], ep[t][..rew], "obs and actions of step {t}");
            assert_eq!(
                got[next..slot],
                last[next..slot],
                "next observation of step {t}"
            );
            for i in 0..3 {
                let want: f64 = (0..m)
                    .map(|k| gamma.powi(k as i32) * ep[t + k][rew + i] as f64)
                    .sum();
                let g = got[rew + i] as f64;
                assert!(
                    (g - want).abs() < 1e-5 * want.abs().max(1.0),
                    "step {t}: {g} != {want}"
                );
            }
            let mask = 1.0 - gamma.powi(m as i32 - 1) * (1.0 - last[slot] as f64);
            assert!(
                (got[slot] as f64 - mask).abs() < 1e-6,
                "step {t}: mask {}",
                got[slot]
            );
        }
        start += len;
    }
    assert!(
        ended > 0,
        "no episode ended in a success: the masked case went unchecked"
    );
}

#[test]
fn every_algorithm_stores_every_step_and_n_step_0_is_refused() {
    for alg in [Algorithm::MaddpgE, Algorithm::MaddpgIcm] {
        let (records, steps, _) = run(alg, 4);
        assert_eq!(records.len(), steps.iter().sum::<usize>(), "{alg:?}");
    }
    let mut cfg = Config::preset("touch").unwrap();
    cfg.train.n_step = 0;
    let err = cfg.validate().unwrap_err().to_string();
    assert!(err.contains("train.n_step = 0 is outside [1, 50]"), "{err}");
}
