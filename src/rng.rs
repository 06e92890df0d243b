//! The one seeded random number generator. The trainer owns it and lends it to everything that
//! draws (initial weights, exploration noise, replay sampling, random starts, the target's
//! noise), so a seed fixes a run bit for bit on one build. candle's own CPU RNG cannot be seeded,
//! which is why nothing here ever calls `Tensor::randn`.
//!
//! ```
//! use maddpg_e::rng::Rng;
//! let (mut a, mut b) = (Rng::new(7), Rng::new(7));
//! assert_eq!(a.uniform(-1.0, 1.0), b.uniform(-1.0, 1.0));
//! assert_eq!(a.normal(), b.normal());
//!
//! // A checkpoint stores the state; the restored generator continues the same stream.
//! let state = a.state();
//! let mut c = Rng::from_state(&state);
//! assert_eq!(a.normal(), c.normal());
//! ```

use rand::{Rng as _, RngCore, SeedableRng};
// `rand`'s `StdRng` is this generator (ChaCha12) behind a wrapper that hides its position;
// using it directly gives the same streams and lets a checkpoint save and restore the state.
use rand_chacha::ChaCha12Rng;
use serde::{Deserialize, Serialize};

/// A seeded generator with the few distributions the project needs.
#[derive(Clone, Debug)]
pub struct Rng {
    inner: ChaCha12Rng,
    /// The polar method makes normals in pairs; the second waits here.
    spare: Option<f64>,
}

impl Rng {
    /// A generator fixed by `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng {
            inner: ChaCha12Rng::seed_from_u64(seed),
            spare: None,
        }
    }

    /// Where the generator stands, for a checkpoint.
    pub fn state(&self) -> RngState {
        RngState {
            seed: self.inner.get_seed(),
            stream: self.inner.get_stream(),
            word_pos: self.inner.get_word_pos(),
            spare: self.spare,
        }
    }

    /// The generator at a saved [`RngState`].
    pub fn from_state(s: &RngState) -> Rng {
        let mut inner = ChaCha12Rng::from_seed(s.seed);
        inner.set_stream(s.stream);
        inner.set_word_pos(s.word_pos);
        Rng {
            inner,
            spare: s.spare,
        }
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.inner.random::<f64>()
    }

    /// Uniform integer in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        self.inner.random_range(0..n)
    }

    /// A raw 64-bit draw, for seeding a derived generator.
    pub fn next_u64(&mut self) -> u64 {
        self.inner.next_u64()
    }

    /// Standard normal, by Marsaglia's polar method (Box-Muller without the trigonometry).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.inner.random::<f64>() - 1.0;
            let v = 2.0 * self.inner.random::<f64>() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let m = (-2.0 * s.ln() / s).sqrt();
                self.spare = Some(v * m);
                return u * m;
            }
        }
    }

    /// Fills `out` with `N(0, std^2)` draws, as `f32` (network initialisation, noise).
    pub fn fill_normal(&mut self, out: &mut [f32], std: f64) {
        for x in out {
            *x = (self.normal() * std) as f32;
        }
    }

    /// Fills `out` with `U(-bound, bound)` draws, as `f32`.
    pub fn fill_uniform(&mut self, out: &mut [f32], bound: f64) {
        for x in out {
            *x = self.uniform(-bound, bound) as f32;
        }
    }
}

/// A generator's full state: the ChaCha key, stream and position, and the waiting normal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RngState {
    pub seed: [u8; 32],
    pub stream: u64,
    pub word_pos: u128,
    pub spare: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Switching from `rand::rngs::StdRng` to `ChaCha12Rng` must not change any stream: every
    /// run reported before the switch stays reproducible.
    #[test]
    fn same_stream_as_std_rng() {
        let mut ours = Rng::new(42);
        let mut std = rand::rngs::StdRng::seed_from_u64(42);
        for _ in 0..1000 {
            assert_eq!(ours.next_u64(), std.next_u64());
        }
    }
}
