//! The replay buffer: one flat `f32` ring of joint transitions, sampled with the trainer's RNG.
//!
//! A record is `obs [N * OBS] | act [N * 2] | rew [N] | next_obs [N * OBS] | terminated [1]` for
//! `N` chasers with observations of `OBS` floats ([`crate::env::obs::obs_dim`]); `terminated` is
//! 1.0 or 0.0 (truncation is not stored: it does not mask the bootstrap). A buffer made
//! [`Replay::with_labels`] appends `label [N * 2]` to every record: the script's action for the
//! record's state (`train.dagger`), which the actors imitate. No tensor is made per transition: a
//! sample gathers rows into one contiguous [`Batch`], which becomes a handful of tensors per
//! update. Memory grows with use up to the capacity.
//!
//! ```
//! use maddpg_e::replay::{Replay, Transition};
//! use maddpg_e::rng::Rng;
//! use maddpg_e::world::Team;
//! let mut rb = Replay::new(2, Team::default()); // 3 chasers, 18 floats each
//! let t = Transition { obs: &[0.0; 54], act: &[0.0; 6], rew: &[1.0; 3], next_obs: &[0.0; 54], terminated: false };
//! for _ in 0..3 { rb.push(&t); }
//! assert_eq!(rb.len(), 2); // the oldest was overwritten
//! let b = rb.sample(4, &mut Rng::new(0));
//! assert_eq!(b.rew, vec![1.0; 12]);
//! ```

use crate::env::obs::obs_dim;
use crate::env::world::Team;
use crate::error::{Error, Result};
use crate::rng::Rng;

/// Floats of one chaser's action.
pub const ACT_DIM: usize = 2;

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
    /// The last `demo` of the `size` rows are demonstrations ([`Replay::sample_kept`]), which
    /// the actors also imitate (`train.demo_bc`); 0 in a plain sample.
    pub demo: usize,
    pub obs: Vec<f32>,
    pub act: Vec<f32>,
    pub rew: Vec<f32>,
    pub next_obs: Vec<f32>,
    pub terminated: Vec<f32>,
    /// `label [B, N * 2]` from a buffer made [`Replay::with_labels`]; empty otherwise.
    pub label: Vec<f32>,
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
    /// Chasers, and floats of their joint observation and joint action.
    chasers: usize,
    obs_all: usize,
    act_all: usize,
    /// Floats of a record's label: `act_all` with labels, else 0.
    lab_all: usize,
    /// Floats per record.
    rec: usize,
    /// Records `0..keep` are never overwritten: the demonstrations ([`Replay::protect`]).
    keep: usize,
}

impl Replay {
    /// An empty buffer for `capacity` joint transitions of `team`'s chasers.
    pub fn new(capacity: usize, team: Team) -> Replay {
        Replay::with_layout(capacity, team.chasers, obs_dim(team))
    }

    /// An empty buffer for `capacity` joint transitions of `n` agents whose observations have
    /// `obs` floats each (the learned target's own buffer is one agent's).
    pub fn with_layout(capacity: usize, n: usize, obs: usize) -> Replay {
        let (obs_all, act_all) = (n * obs, n * ACT_DIM);
        Replay {
            data: Vec::new(),
            capacity,
            len: 0,
            next: 0,
            chasers: n,
            obs_all,
            act_all,
            lab_all: 0,
            rec: 2 * obs_all + act_all + n + 1,
            keep: 0,
        }
    }

    /// An empty buffer as [`Replay::new`] whose records also hold a label: a joint action
    /// (`train.dagger`: the script's action for the record's state), stored by
    /// [`Replay::push_labelled`] and sampled into [`Batch::label`].
    ///
    /// ```
    /// use maddpg_e::replay::{Replay, Transition};
    /// use maddpg_e::rng::Rng;
    /// use maddpg_e::world::Team;
    /// let mut rb = Replay::with_labels(4, Team::default());
    /// let t = Transition { obs: &[0.0; 54], act: &[0.0; 6], rew: &[1.0; 3], next_obs: &[0.0; 54], terminated: false };
    /// rb.push_labelled(&t, &[0.5; 6]);
    /// assert_eq!(rb.record_len(), 2 * 54 + 6 + 3 + 1 + 6);
    /// assert_eq!(rb.sample(2, &mut Rng::new(0)).label, vec![0.5; 12]);
    /// ```
    pub fn with_labels(capacity: usize, team: Team) -> Replay {
        let mut rb = Replay::new(capacity, team);
        rb.lab_all = rb.act_all;
        rb.rec += rb.lab_all;
        rb
    }

    /// Whether records hold a label ([`Replay::with_labels`]).
    pub fn labelled(&self) -> bool {
        self.lab_all > 0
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
        (&self.data[..self.len * self.rec], self.next)
    }

    /// Floats per stored transition.
    pub fn record_len(&self) -> usize {
        self.rec
    }

    /// A buffer shaped as `empty` holding `data` (whole records, see [`Replay::raw`]) with
    /// `next` the slot written next; refuses sizes that do not fit.
    pub fn from_raw(empty: Replay, data: Vec<f32>, next: usize) -> Result<Replay> {
        let (rec, capacity) = (empty.rec, empty.capacity);
        let len = data.len() / rec;
        if !data.len().is_multiple_of(rec)
            || len > capacity
            || next >= capacity.max(1)
            || (len < capacity && next != len)
        {
            return Err(Error::Checkpoint(format!(
                "replay state of {} floats (next {next}) does not fit a buffer of {capacity} records of {rec}",
                data.len()
            )));
        }
        Ok(Replay {
            data,
            len,
            next,
            ..empty
        })
    }

    /// Keeps every record stored so far for the rest of the run (the demonstrations that
    /// `train.demo_bc` imitates): once full, the ring overwrites only the records after them.
    /// Call it before the buffer first fills (the config makes sure the demonstrations fit).
    pub fn protect(&mut self) {
        self.keep = self.len.min(self.capacity.saturating_sub(1));
    }

    /// How many records [`Replay::protect`] keeps (0 if it was not called).
    pub fn kept(&self) -> usize {
        self.keep
    }

    /// This buffer with its first `keep` records kept, as a checkpoint saved it; refuses a
    /// count that does not fit the stored records.
    pub fn with_kept(mut self, keep: usize) -> Result<Replay> {
        if keep > self.len || (keep > 0 && keep >= self.capacity) || self.next < keep {
            return Err(Error::Checkpoint(format!(
                "{keep} kept replay records do not fit a buffer of {} records (next {}, capacity {})",
                self.len, self.next, self.capacity
            )));
        }
        self.keep = keep;
        Ok(self)
    }

    /// Stores `t`, overwriting the oldest transition (after the kept ones) once full.
    pub fn push(&mut self, t: &Transition) {
        self.push_labelled(t, &[]);
    }

    /// Stores `t` with `label` after it; `label` holds a joint action in a buffer
    /// [`Replay::with_labels`], nothing in any other.
    pub fn push_labelled(&mut self, t: &Transition, label: &[f32]) {
        let (n, obs_all, act_all, len) = (self.chasers, self.obs_all, self.act_all, self.rec);
        assert_eq!(label.len(), self.lab_all, "label size");
        debug_assert_eq!(t.obs.len(), obs_all);
        debug_assert_eq!(t.act.len(), act_all);
        debug_assert_eq!(t.rew.len(), n);
        let at = self.next * len;
        if at == self.data.len() {
            self.data.resize(at + len, 0.0);
        }
        let rec = &mut self.data[at..at + len];
        let (o, rest) = rec.split_at_mut(obs_all);
        let (a, rest) = rest.split_at_mut(act_all);
        let (r, rest) = rest.split_at_mut(n);
        let (no, d) = rest.split_at_mut(obs_all);
        o.copy_from_slice(t.obs);
        a.copy_from_slice(t.act);
        r.copy_from_slice(t.rew);
        no.copy_from_slice(t.next_obs);
        d[0] = t.terminated as u8 as f32;
        d[1..].copy_from_slice(label);
        self.next = if self.next + 1 >= self.capacity {
            self.keep
        } else {
            self.next + 1
        };
        self.len = (self.len + 1).min(self.capacity);
    }

    /// `size` transitions drawn uniformly with replacement (openai/maddpg's sampler).
    pub fn sample(&self, size: usize, rng: &mut Rng) -> Batch {
        assert!(self.len > 0, "sampling an empty replay buffer");
        let (n, obs_all, act_all) = (self.chasers, self.obs_all, self.act_all);
        let mut b = Batch {
            size: 0,
            demo: 0,
            obs: Vec::with_capacity(size * obs_all),
            act: Vec::with_capacity(size * act_all),
            rew: Vec::with_capacity(size * n),
            next_obs: Vec::with_capacity(size * obs_all),
            terminated: Vec::with_capacity(size),
            label: Vec::with_capacity(size * self.lab_all),
        };
        self.draw(&mut b, size, self.len, rng);
        b
    }

    /// `size` more rows for `b`, drawn uniformly from the kept records (the demonstrations),
    /// counted in `b.demo`; nothing if no record is kept.
    pub fn sample_kept(&self, b: &mut Batch, size: usize, rng: &mut Rng) {
        if self.keep > 0 {
            self.draw(b, size, self.keep, rng);
            b.demo += size;
        }
    }

    /// Appends `size` records drawn from the first `upto` to `b`.
    fn draw(&self, b: &mut Batch, size: usize, upto: usize, rng: &mut Rng) {
        let (n, obs_all, act_all, len) = (self.chasers, self.obs_all, self.act_all, self.rec);
        for _ in 0..size {
            let at = rng.below(upto) * len;
            let rec = &self.data[at..at + len];
            let (o, rest) = rec.split_at(obs_all);
            let (a, rest) = rest.split_at(act_all);
            let (r, rest) = rest.split_at(n);
            let (no, d) = rest.split_at(obs_all);
            b.obs.extend_from_slice(o);
            b.act.extend_from_slice(a);
            b.rew.extend_from_slice(r);
            b.next_obs.extend_from_slice(no);
            b.terminated.push(d[0]);
            b.label.extend_from_slice(&d[1..]);
        }
        b.size += size;
    }
}
