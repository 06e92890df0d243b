//! Eqs. 10-14 on a seven-episode sequence worked out by hand, with phi = 0.25 so that joy does
//! not swamp everything (delta = omega = k = 0.5, rho in [-1, 2], r_joy = 10, r_fear = -2).
//! Every input is a binary fraction, so each sum below is exact in floating point.
//!
//! | m | K_joy | K_sad | K_fear | r_sad | H_change | H_m | E | rho (raw) | C |
//! |---|---|---|---|---|---|---|---|---|---|
//! | 1 | 0 | 3 | 1 | -0.25 | -1 - 0.375 = -1.375 | -1.375 | 0 | 0/-1.375 = -0 | -0 |
//! | 2 | 1 | 2 | 0 | -0.75 | 2.5 - 0.75 = 1.75 | 0.375 | 1 | -3.667, clamped -1 | 0.5 e^-1 |
//! | 3 | 0 | 3 | 0 | -0.25 | -0.375 | 0 | 0 | +inf, guarded 1 | 1 |
//! | 4 | 3 | 0 | 0 | 0 | 7.5 | 7.5 | 1 | 0 | 0.5 |
//! | 5 | 0 | 3 | 3 | -1 | -3 - 1.5 = -4.5 | 3 | 0 | 2.5, clamped 2 | 2 |
//! | 6 | 1 | 2 | 1 | -0.5 | 2.5 - 1 - 0.5 = 1 | 4 | 1 | 0.75 | 0.5 e^0.75 |
//! | 7 | 0 | 3 | 0 | 0 | 0 | 4 | 0 | 1 | 1 |

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use maddpg_e::config::EmotionConfig;
use maddpg_e::emotion::{Emotion, EpisodeCounts};

fn counts(k_joy: usize, k_sad: usize, k_fear: usize, r_sad: f64) -> EpisodeCounts {
    EpisodeCounts {
        k_joy,
        k_sad,
        k_fear,
        r_sad,
    }
}

fn module() -> Emotion {
    let cfg = EmotionConfig {
        phi: 0.25,
        ..EmotionConfig::default()
    };
    Emotion::new(cfg, 10.0, -2.0)
}

#[test]
fn seven_episodes_by_hand() {
    let mut em = module();
    assert_eq!(em.causal_coefficient(), 1.0); // eq. 13: episode 1 uses r_e itself

    let s1 = em.finish_episode(&counts(0, 3, 1, -0.25));
    assert_eq!(
        (s1.m, s1.h_change, s1.h_prev, s1.h, s1.e),
        (1, -1.375, 0.0, -1.375, 0)
    );
    assert_eq!(s1.c, 0.0); // E = 0: C = rho = 0 / -1.375
    assert_eq!(s1.relabel_coefficient(), 1.0); // eq. 13, m = 1
    assert_eq!(em.causal_coefficient(), 0.0); // episode 2 runs with C_1

    // Sign change of H, and rho below rho_min.
    let s2 = em.finish_episode(&counts(1, 2, 0, -0.75));
    assert_eq!((s2.h_change, s2.h, s2.e), (1.75, 0.375, 1));
    assert!((s2.rho_raw + 3.666_666_666_666_666_5).abs() < 1e-12);
    assert_eq!(s2.rho, -1.0);
    assert!((s2.c - 0.183_939_720_585_721_17).abs() < 1e-15); // 0.5 e^-1
    assert!((s2.c_raw - 0.012_780_766_603_253_701).abs() < 1e-15); // 0.5 e^(-11/3)
    assert_eq!(s2.relabel_coefficient(), s2.c);

    // H_m = 0: the raw ratio is infinite, the guard makes rho = 1.
    let s3 = em.finish_episode(&counts(0, 3, 0, -0.25));
    assert_eq!((s3.h_change, s3.h, s3.e), (-0.375, 0.0, 0));
    assert!(s3.rho_raw.is_infinite() && s3.c_raw.is_infinite());
    assert_eq!((s3.rho, s3.c), (1.0, 1.0));

    let s4 = em.finish_episode(&counts(3, 0, 0, 0.0));
    assert_eq!((s4.h_change, s4.h, s4.e, s4.rho), (7.5, 7.5, 1, 0.0));
    assert_eq!(s4.c, 0.5); // k e^0

    // rho above rho_max, while H fell (E = 0: C = rho).
    let s5 = em.finish_episode(&counts(0, 3, 3, -1.0));
    assert_eq!((s5.h_change, s5.h, s5.e), (-4.5, 3.0, 0));
    assert_eq!((s5.rho_raw, s5.rho, s5.c_raw, s5.c), (2.5, 2.0, 2.5, 2.0));

    let s6 = em.finish_episode(&counts(1, 2, 1, -0.5));
    assert_eq!((s6.h_change, s6.h, s6.e, s6.rho), (1.0, 4.0, 1, 0.75));
    assert!((s6.c - 1.058_500_008_306_337_4).abs() < 1e-15); // 0.5 e^0.75

    // H unchanged: eq. 12's "H_m <= H_{m-1}" gives E = 0.
    let s7 = em.finish_episode(&counts(0, 3, 0, 0.0));
    assert_eq!(
        (s7.h_change, s7.h, s7.e, s7.rho, s7.c),
        (0.0, 4.0, 0, 1.0, 1.0)
    );
    assert_eq!(em.episodes(), 7);
    assert_eq!(em.h(), 4.0);
    assert_eq!(em.causal_coefficient(), 1.0);
}

#[test]
fn default_weights_follow_eq11() {
    // phi = 1, delta = omega = 0.5: 1 * 2 * 10 + 0.5 * 1 * (-2) + 0.5 * 1 * (-0.07) = 18.965
    let mut em = Emotion::new(EmotionConfig::default(), 10.0, -2.0);
    let s = em.finish_episode(&counts(2, 1, 1, -0.07));
    assert!((s.h_change - 18.965).abs() < 1e-12);
    assert_eq!(s.e, 1);
    assert!((s.c - 0.5).abs() < 1e-15);
}

/// The sandbox (the page's hand-made sequences) is the same module: the seven-episode sequence
/// gives what `Emotion` gives episode by episode, and bad counts are errors naming the episode.
#[test]
fn the_sandbox_sequence_is_the_training_module_and_names_bad_counts() {
    use maddpg_e::emotion::{sequence, SANDBOX_OUTPUTS};
    let eps = [
        (1, 0, -0.05),
        (0, 1, -0.08),
        (3, 0, 0.0),
        (0, 0, -0.02),
        (2, 2, -0.1),
    ];
    let inputs: Vec<f64> = eps
        .iter()
        .flat_map(|&(j, f, r)| [j as f64, f as f64, r])
        .collect();
    let out = sequence(EmotionConfig::default(), 10.0, -2.0, 3, &inputs).unwrap();
    let mut em = Emotion::new(EmotionConfig::default(), 10.0, -2.0);
    let w = SANDBOX_OUTPUTS.len();
    for (m, &(j, f, r)) in eps.iter().enumerate() {
        let k_sad = 3 - j;
        let r_sad = if k_sad == 0 { 0.0 } else { r };
        let s = em.finish_episode(&EpisodeCounts {
            k_joy: j,
            k_sad,
            k_fear: f,
            r_sad,
        });
        let row = &out[m * w..(m + 1) * w];
        assert_eq!(
            row,
            &[
                k_sad as f64,
                s.h_change,
                s.h_prev,
                s.h,
                s.e as f64,
                s.rho,
                s.c_raw,
                s.c
            ]
        );
    }
    let err = sequence(
        EmotionConfig::default(),
        10.0,
        -2.0,
        3,
        &[0.0, 0.0, 0.0, 4.0, 0.0, 0.0],
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("episode 2: K_joy = 4 is not a whole number in [0, 3]"),
        "{err}"
    );
    let err = sequence(EmotionConfig::default(), 10.0, -2.0, 3, &[0.0, 0.0, 0.5])
        .unwrap_err()
        .to_string();
    assert!(err.contains("r_sad = 0.5"), "{err}");
}
