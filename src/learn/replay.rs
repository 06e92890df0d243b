//! The replay buffer: one flat `f32` ring of joint transitions, sampled with the trainer's RNG.
//!
//! A record is `obs [N * OBS] | act [N * 2] | rew [N] | next_obs [N * OBS] | terminated [1]`.
//! No tensor is made per transition: a sample gathers rows into one contiguous [`Batch`], which
//! becomes a handful of tensors per update. Memory grows with use up to the capacity.
//!
//! ```
//! use maddpg_e::replay::{Replay, Transition};
//! use maddpg_e::rng::Rng;
//! let mut rb = Replay::new(2);
//! let t = Transition { obs: &[0.0; 54], act: &[0.0; 6], rew: &[1.0; 3], next_obs: &[0.0; 54], terminated: false };
//! for _ in 0..3 { rb.push(&t); }
//! assert_eq!(rb.len(), 2); // the oldest was overwritten
//! let b = rb.sample(4, &mut Rng::new(0));
//! assert_eq!(b.rew, vec![1.0; 12]);
//! ```

use crate::error::{Error, Result};
use crate::obs::OBS_DIM;
use crate::rng::Rng;
use crate::world::N_CHASERS;

/// Floats of one chaser's action.
pub const ACT_DIM: usize = 2;
const OBS_ALL: usize = N_CHASERS * OBS_DIM;
const ACT_ALL: usize = N_CHASERS * ACT_DIM;
const REC: usize = 2 * OBS_ALL + ACT_ALL + N_CHASERS + 1;

/// One joint transition, borrowed.
pub struct Transition<'a> {
    pub obs: &'a [f32],
    pub act: &'a [f32],
    /// The reward each chaser's critic learns from.
    pub rew: &'a [f32],
    pub next_obs: &'a [f32],
    /// Success ended the episode: mask the bootstrap. (Truncation is not stored: it is not.)
    pub terminated: bool,
}

/// A sampled minibatch, row-major: `obs [B, N * OBS]`, `act [B, N * 2]`, `rew [B, N]`,
/// `next_obs [B, N * OBS]`, `terminated [B]` (1.0 or 0.0).
#[derive(Clone, Debug, Default)]
pub struct Batch {
    pub size: usize,
    pub obs: Vec<f32>,
    pub act: Vec<f32>,
    pub rew: Vec<f32>,
    pub next_obs: Vec<f32>,
    pub terminated: Vec<f32>,
}

impl Batch {
    /// The mean |reward| over the batch and the chasers: the scale of the critics' targets
    /// (eq. 13 scales r_e by C for MADDPG-E).
    pub fn mean_abs_reward(&self) -> f64 {
        self.rew.iter().map(|r| r.abs() as f64).sum::<f64>() / self.rew.len() as f64
    }
}

/// The ring buffer.
#[derive(Clone, Debug)]
pub struct Replay {
    data: Vec<f32>,
    capacity: usize,
    len: usize,
    next: usize,
}

impl Replay {
    /// An empty buffer for `capacity` transitions.
    pub fn new(capacity: usize) -> Replay {
        Replay {
            data: Vec::new(),
            capacity,
            len: 0,
            next: 0,
        }
    }

    /// Transitions held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is held yet.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The stored records (`len` of them, [`Replay::record_len`] floats each) and the slot
    /// written next, for a checkpoint.
    pub fn raw(&self) -> (&[f32], usize) {
        (&self.data[..self.len * REC], self.next)
    }

    /// Floats per stored transition.
    pub fn record_len() -> usize {
        REC
    }

    /// A buffer of `capacity` holding `data` (whole records, see [`Replay::raw`]) with `next`
    /// the slot written next; refuses sizes that do not fit.
    pub fn from_raw(capacity: usize, data: Vec<f32>, next: usize) -> Result<Replay> {
        let len = data.len() / REC;
        if data.len() % REC != 0
            || len > capacity
            || next >= capacity.max(1)
            || (len < capacity && next != len)
        {
            return Err(Error::Checkpoint(format!(
                "replay state of {} floats (next {next}) does not fit a buffer of {capacity} records of {REC}",
                data.len()
            )));
        }
        Ok(Replay {
            data,
            capacity,
            len,
            next,
        })
    }

    /// Stores `t`, overwriting the oldest transition once full.
    pub fn push(&mut self, t: &Transition) {
        debug_assert_eq!(t.obs.len(), OBS_ALL);
        debug_assert_eq!(t.act.len(), ACT_ALL);
        debug_assert_eq!(t.rew.len(), N_CHASERS);
        let at = self.next * REC;
        if at == self.data.len() {
            self.data.resize(at + REC, 0.0);
        }
        let rec = &mut self.data[at..at + REC];
        let (o, rest) = rec.split_at_mut(OBS_ALL);
        let (a, rest) = rest.split_at_mut(ACT_ALL);
        let (r, rest) = rest.split_at_mut(N_CHASERS);
        let (no, d) = rest.split_at_mut(OBS_ALL);
        o.copy_from_slice(t.obs);
        a.copy_from_slice(t.act);
        r.copy_from_slice(t.rew);
        no.copy_from_slice(t.next_obs);
        d[0] = t.terminated as u8 as f32;
        self.next = (self.next + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
    }

    /// `size` transitions drawn uniformly with replacement (openai/maddpg's sampler).
    pub fn sample(&self, size: usize, rng: &mut Rng) -> Batch {
        assert!(self.len > 0, "sampling an empty replay buffer");
        let mut b = Batch {
            size,
            obs: Vec::with_capacity(size * OBS_ALL),
            act: Vec::with_capacity(size * ACT_ALL),
            rew: Vec::with_capacity(size * N_CHASERS),
            next_obs: Vec::with_capacity(size * OBS_ALL),
            terminated: Vec::with_capacity(size),
        };
        for _ in 0..size {
            let at = rng.below(self.len) * REC;
            let rec = &self.data[at..at + REC];
            let (o, rest) = rec.split_at(OBS_ALL);
            let (a, rest) = rest.split_at(ACT_ALL);
            let (r, rest) = rest.split_at(N_CHASERS);
            let (no, d) = rest.split_at(OBS_ALL);
            b.obs.extend_from_slice(o);
            b.act.extend_from_slice(a);
            b.rew.extend_from_slice(r);
            b.next_obs.extend_from_slice(no);
            b.terminated.push(d[0]);
        }
        b
    }
}
