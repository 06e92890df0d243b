//! Helpers shared by the learner tests (`mod common;` in each).

use maddpg_e::replay::{Batch, Replay, Transition};
use maddpg_e::rng::Rng;

/// A joint observation: three chasers of 18 values.
pub const OBS: usize = 3 * 18;

/// `size` seeded random transitions (observations, actions and rewards uniform in [-1, 1]),
/// every `terminal_every`-th one terminal, drawn back as a batch.
pub fn random_batch(size: usize, seed: u64, terminal_every: usize) -> Batch {
    let mut rng = Rng::new(seed);
    let mut rb = Replay::new(size, maddpg_e::world::Team::default());
    let (mut o, mut a, mut n, mut r) = (vec![0f32; OBS], vec![0f32; 6], vec![0f32; OBS], [0f32; 3]);
    for k in 0..size {
        rng.fill_uniform(&mut o, 1.0);
        rng.fill_uniform(&mut a, 1.0);
        rng.fill_uniform(&mut n, 1.0);
        rng.fill_uniform(&mut r, 1.0);
        rb.push(&Transition {
            obs: &o,
            act: &a,
            rew: &r,
            next_obs: &n,
            terminated: k % terminal_every == 0,
        });
    }
    rb.sample(size, &mut rng)
}
