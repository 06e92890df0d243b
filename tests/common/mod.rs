//! Helpers shared by the test crates (`mod common;` in each).

use maddpg_e::replay::{Batch, Replay, Transition};
use maddpg_e::rng::Rng;

/// A joint observation: three chasers of 18 values.
#[allow(dead_code)] // each test crate uses some of these helpers
pub const OBS: usize = 3 * 18;

/// `size` seeded random transitions (observations, actions and rewards uniform in [-1, 1]),
/// every `terminal_every`-th one terminal, drawn back as a batch.
#[allow(dead_code)]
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

/// The `touch` preset's MADDPG on random starts for `episodes` episodes that never update,
/// so that two runs which differ in one option take the same steps.
#[allow(dead_code)] // not every test crate runs a trainer
pub fn frozen_config(episodes: usize, seed: u64) -> maddpg_e::config::Config {
    let mut cfg = maddpg_e::config::Config::preset("touch").unwrap();
    cfg.train.algorithm = maddpg_e::config::Algorithm::Maddpg;
    cfg.train.episodes = episodes;
    cfg.train.learning_starts = 1_000_000;
    cfg.train.replay_capacity = 1_000_000;
    cfg.train.seed = seed;
    cfg.task.start = maddpg_e::config::Start::Random;
    cfg
}

/// Runs `t` to its end: each episode's length, and the replay's records in the order stored.
#[allow(dead_code)]
pub fn run_to_end(t: &mut maddpg_e::trainer::Trainer) -> (Vec<usize>, Vec<Vec<f32>>) {
    let mut steps = Vec::new();
    while !t.finished() {
        t.run_episode().unwrap();
        steps.extend(t.take_rows().iter().map(|r| r.steps));
    }
    let parts = t.snapshot_parts().unwrap();
    let (data, len) = parts.replay;
    (steps, data.chunks_exact(len).map(|r| r.to_vec()).collect())
}

/// Copies the folder `from` to `to`, subfolders included.
#[allow(dead_code)]
pub fn copy_tree(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let t = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &t);
        } else {
            std::fs::copy(e.path(), t).unwrap();
        }
    }
}
