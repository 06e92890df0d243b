//! Potential-based reward shaping (Ng, Harada and Russell 1999) for `train.approach_shaping`:
//! with the potential `Phi(s) = -k d_i` (chaser i's distance to the target), the critics learn
//! from `r + F` with `F = gamma Phi(s') - Phi(s) = k (d_i - gamma d_i')`, and `Phi = 0` at a
//! terminal state, so `F = k d_i` on the step whose search ends the episode. Such an `F` leaves
//! the optimal policies unchanged while it pays every step for the distance closed, the aim
//! included: a chaser that passes a target at 0.03 and one that lands on it differ by the
//! search bonus alone under eq. 5, a cliff the critic smooths away.
//!
//! ```
//! use maddpg_e::shaping::approach;
//! // Closing from 0.5 to 0.4 with k = 1 and gamma = 0.95: 0.5 - 0.95 * 0.4 = 0.12.
//! assert!((approach(1.0, 0.95, 0.5, 0.4, false) - 0.12).abs() < 1e-12);
//! // A search ends the episode: the potential after it is 0.
//! assert!((approach(2.0, 0.95, 0.05, 0.01, true) - 0.1).abs() < 1e-12);
//! ```

/// `F` for one chaser: `k (before - gamma after)`, or `k before` when the step terminated.
pub fn approach(k: f64, gamma: f64, before: f64, after: f64, terminated: bool) -> f64 {
    let next = if terminated { 0.0 } else { gamma * after };
    k * (before - next)
}
