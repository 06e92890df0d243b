//! The emotion module of section 3.2: eqs. 10-14 on plain numbers, once per episode.
//!
//! - eq. 11: `H_change_m = phi K_joy r_joy + delta K_fear r_fear + omega K_sad r_sad`
//! - eq. 10: `H_m = H_{m-1} + H_change_m`, `H_0 = 0`
//! - eq. 12: `E_m = 1` if `H_m > H_{m-1}`, else 0
//! - eq. 14: `C_m = k e^rho` if `E_m = 1`, else `rho`, with `rho = H_{m-1} / H_m`
//! - eq. 13: `r_em = r_e` in episode 1, `C r_e` after
//!
//! The paper's C is unbounded near `H_m = 0`; SPEC 3 adds two guards, both config fields:
//! `rho = 1` when `|H_m| < zero_eps`, and `rho` clamped to `[rho_min, rho_max]`. The unguarded
//! value is reported too, as `c_raw`.
//!
//! ```
//! use maddpg_e::config::EmotionConfig;
//! use maddpg_e::emotion::{Emotion, EpisodeCounts};
//! let mut em = Emotion::new(EmotionConfig::default(), 10.0, -2.0);
//! // One chaser found the target, two did not (mean distance term -0.05), nobody collided.
//! let s = em.finish_episode(&EpisodeCounts { k_joy: 1, k_sad: 2, k_fear: 0, r_sad: -0.05 });
//! // eq. 11: 1.0 * 1 * 10 + 0.5 * 0 * (-2) + 0.5 * 2 * (-0.05) = 9.95
//! assert!((s.h_change - 9.95).abs() < 1e-12);
//! // eq. 12: H rose, so E = 1; eq. 14: C = 0.5 * e^(0 / 9.95) = 0.5
//! assert_eq!(s.e, 1);
//! assert!((s.c - 0.5).abs() < 1e-12);
//! ```

use crate::config::EmotionConfig;

/// What an episode contributes to eq. 11.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EpisodeCounts {
    /// Chasers that searched the target at least once (state 1, joy).
    pub k_joy: usize,
    /// Chasers that never did (state 2, sadness).
    pub k_sad: usize,
    /// Chasers that collided at least once (state 3, fear).
    pub k_fear: usize,
    /// The sad chasers' mean distance term, the reward of state 2.
    pub r_sad: f64,
}

/// The module's output for episode m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EmotionStep {
    /// The episode's number, from 1.
    pub m: usize,
    pub h_change: f64,
    /// H_{m-1}.
    pub h_prev: f64,
    /// H_m.
    pub h: f64,
    /// Eq. 12's emotion E_m, 0 or 1.
    pub e: u8,
    /// H_{m-1} / H_m, unguarded (may be infinite or NaN).
    pub rho_raw: f64,
    /// rho after the zero guard and the clamp.
    pub rho: f64,
    /// Eq. 14 with the unguarded rho.
    pub c_raw: f64,
    /// Eq. 14 with the guarded rho: the coefficient C_m.
    pub c: f64,
}

impl EmotionStep {
    /// The coefficient of r_e in episode m under `relabel` timing: eq. 13's 1 for m = 1, C_m after.
    pub fn relabel_coefficient(&self) -> f64 {
        if self.m <= 1 {
            1.0
        } else {
            self.c
        }
    }
}

/// What the module carries from one episode to the next: H_m, m and C_m.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EmotionState {
    pub h: f64,
    pub m: usize,
    pub last_c: f64,
}

/// The running state H and the episode count.
#[derive(Clone, Debug)]
pub struct Emotion {
    pub cfg: EmotionConfig,
    /// r_joy, the reward of state 1: r1.
    pub r_joy: f64,
    /// r_fear, the reward of state 3: r2.
    pub r_fear: f64,
    h: f64,
    m: usize,
    last_c: f64,
}

impl Emotion {
    /// A module with `H_0 = 0`. `r_joy` and `r_fear` are the rewards r1 and r2 (SPEC 3).
    pub fn new(cfg: EmotionConfig, r_joy: f64, r_fear: f64) -> Emotion {
        Emotion {
            cfg,
            r_joy,
            r_fear,
            h: 0.0,
            m: 0,
            last_c: 1.0,
        }
    }

    /// H after the episodes finished so far.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Episodes finished so far.
    pub fn episodes(&self) -> usize {
        self.m
    }

    /// The running state (H, m, the last C), for a checkpoint.
    pub fn state(&self) -> EmotionState {
        EmotionState {
            h: self.h,
            m: self.m,
            last_c: self.last_c,
        }
    }

    /// Continues from a saved [`EmotionState`].
    pub fn restore(&mut self, s: &EmotionState) {
        self.h = s.h;
        self.m = s.m;
        self.last_c = s.last_c;
    }

    /// The coefficient of r_e in the episode now running under `causal` timing:
    /// 1 in episode 1 (eq. 13), C_{m-1} after.
    pub fn causal_coefficient(&self) -> f64 {
        if self.m == 0 {
            1.0
        } else {
            self.last_c
        }
    }

    /// Eqs. 10-14 for the episode that just ended.
    pub fn finish_episode(&mut self, k: &EpisodeCounts) -> EmotionStep {
        let cfg = &self.cfg;
        // eq. 11
        let h_change = cfg.phi * k.k_joy as f64 * self.r_joy
            + cfg.delta * k.k_fear as f64 * self.r_fear
            + cfg.omega * k.k_sad as f64 * k.r_sad;
        let h_prev = self.h;
        let h = h_prev + h_change; // eq. 10
        let e = u8::from(h > h_prev); // eq. 12
        let rho_raw = h_prev / h;
        // SPEC 3's guards: rho = 1 at H_m ~ 0, then the clamp.
        let guarded = if h.abs() < cfg.zero_eps { 1.0 } else { rho_raw };
        let rho = guarded.clamp(cfg.rho_min, cfg.rho_max);
        // eq. 14: C = k e^rho when E = 1, rho when E = 0
        let coef = |r: f64| if e == 1 { cfg.k * r.exp() } else { r };
        let step = EmotionStep {
            m: self.m + 1,
            h_change,
            h_prev,
            h,
            e,
            rho_raw,
            rho,
            c_raw: coef(rho_raw),
            c: coef(rho),
        };
        self.h = h;
        self.m += 1;
        self.last_c = step.c;
        step
    }
}

/// The emotion sandbox's input per episode (the page builds a sequence by hand), in order.
pub const SANDBOX_INPUTS: [&str; 3] = ["K_joy", "K_fear", "r_sad"];
/// The sandbox's output per episode, in order.
pub const SANDBOX_OUTPUTS: [&str; 8] =
    ["K_sad", "H_change", "H_prev", "H", "E", "rho", "C_raw", "C"];

/// Eqs. 10-14 over a hand-made sequence of episodes from `H_0 = 0`, for teaching them without
/// training: `inputs` holds [`SANDBOX_INPUTS`] per episode, the result [`SANDBOX_OUTPUTS`] per
/// episode. It runs the same [`Emotion`] as training, so the two cannot disagree.
///
/// ```
/// use maddpg_e::config::EmotionConfig;
/// use maddpg_e::emotion::{sequence, SANDBOX_OUTPUTS};
/// // A success (one chaser found it, the two others 0.5 away on average), then a failure.
/// let out = sequence(EmotionConfig::default(), 10.0, -2.0, 3, &[1.0, 0.0, -0.05, 0.0, 0.0, -0.05]).unwrap();
/// let w = SANDBOX_OUTPUTS.len();
/// assert!((out[3] - 9.95).abs() < 1e-12); // H_1
/// assert!((out[w + 3] - 9.875).abs() < 1e-12); // H_2 = 9.95 + 0.5 * 3 * (-0.05)
/// assert_eq!(out[w + 4], 0.0); // E_2: H fell
/// ```
pub fn sequence(
    cfg: EmotionConfig,
    r_joy: f64,
    r_fear: f64,
    chasers: usize,
    inputs: &[f64],
) -> crate::Result<Vec<f64>> {
    let w = SANDBOX_INPUTS.len();
    if !inputs.len().is_multiple_of(w) {
        return Err(crate::Error::Input(format!(
            "the sandbox takes {w} numbers per episode ({}), got {}",
            SANDBOX_INPUTS.join(", "),
            inputs.len()
        )));
    }
    let mut em = Emotion::new(cfg, r_joy, r_fear);
    let mut out = Vec::with_capacity(inputs.len() / w * SANDBOX_OUTPUTS.len());
    for (m, ep) in inputs.chunks(w).enumerate() {
        let count = |k: usize| -> crate::Result<usize> {
            let x = ep[k];
            if x.fract() != 0.0 || !(0.0..=chasers as f64).contains(&x) {
                return Err(crate::Error::Input(format!(
                    "episode {}: {} = {x} is not a whole number in [0, {chasers}]",
                    m + 1,
                    SANDBOX_INPUTS[k]
                )));
            }
            Ok(x as usize)
        };
        let (k_joy, k_fear) = (count(0)?, count(1)?);
        let r_sad = ep[2];
        if !(r_sad.is_finite() && r_sad <= 0.0) {
            return Err(crate::Error::Input(format!(
                "episode {}: r_sad = {r_sad} is not a number in (-inf, 0]",
                m + 1
            )));
        }
        let k_sad = chasers - k_joy;
        let s = em.finish_episode(&EpisodeCounts {
            k_joy,
            k_sad,
            k_fear,
            r_sad: if k_sad == 0 { 0.0 } else { r_sad },
        });
        out.extend([
            k_sad as f64,
            s.h_change,
            s.h_prev,
            s.h,
            s.e as f64,
            s.rho,
            s.c_raw,
            s.c,
        ]);
    }
    Ok(out)
}
