//! The emotion module's parameters, eqs. 10-14 (SPEC 3).

use serde::{Deserialize, Serialize};

/// When the emotion coefficient of an episode is applied (SPEC 3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Timing {
    /// Hold episode m's transitions until it ends, then label them with C_m.
    #[default]
    Relabel,
    /// Label episode m's transitions with C_{m-1}, known when the episode starts.
    Causal,
}

/// The emotion module, eqs. 10-14 (SPEC 3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EmotionConfig {
    /// Eq. 11's weight of joy, phi in [0, 1]; SPEC 3: 1.0.
    pub phi: f64,
    /// Eq. 11's weight of fear, delta in [0, 1]; SPEC 3: 0.5.
    pub delta: f64,
    /// Eq. 11's weight of sadness, omega in [0, 1]; SPEC 3: 0.5.
    pub omega: f64,
    /// Eq. 14's emotional motivation reward parameter k in [0, 1]; SPEC 3: 0.5.
    pub k: f64,
    /// Lower clamp of rho = H_{m-1}/H_m (the paper leaves it unbounded); SPEC 3: -1.
    pub rho_min: f64,
    /// Upper clamp of rho; SPEC 3: 2.
    pub rho_max: f64,
    /// |H_m| below this counts as zero, and rho = 1; SPEC 3: 1e-6.
    pub zero_eps: f64,
    /// Relabel (default) or causal timing of C.
    pub timing: Timing,
}

impl Default for EmotionConfig {
    fn default() -> Self {
        EmotionConfig {
            phi: 1.0,
            delta: 0.5,
            omega: 0.5,
            k: 0.5,
            rho_min: -1.0,
            rho_max: 2.0,
            zero_eps: 1e-6,
            timing: Timing::Relabel,
        }
    }
}
