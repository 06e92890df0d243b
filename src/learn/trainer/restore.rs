//! The trainer's state in and out: checkpoints (weights and config, the file the page and
//! `eval` load) and snapshots (everything, between episodes, for `--resume`).

use super::{empty_replay, Trainer};
use crate::error::Result;
use crate::learn::replay::Replay;
use crate::rng::Rng;

impl Trainer {
    /// The weights and the config, as safetensors bytes.
    pub fn save_checkpoint(&self) -> Result<Vec<u8>> {
        crate::learn::checkpoint::save(&self.cfg, &self.named_vars())
    }

    /// The whole training state (see [`crate::learn::snapshot`]) as bytes, between episodes only.
    pub fn snapshot(&self) -> Result<Vec<u8>> {
        crate::learn::snapshot::to_bytes(&self.snapshot_parts()?)
    }

    /// What a snapshot holds, borrowed where it is large (the replay buffer).
    pub fn snapshot_parts(&self) -> Result<crate::learn::snapshot::Parts<'_>> {
        if !self.between_episodes {
            return Err(crate::Error::Input(
                "a snapshot is taken between episodes only".into(),
            ));
        }
        let (replay, replay_next) = self.replay.raw();
        let mut opts = vec![
            ("actor", &self.agents.actor_opt),
            ("critic", &self.agents.critic_opt),
        ];
        if let Some(icm) = &self.icm {
            opts.push(("icm", &icm.opt));
        }
        if let Some(prey) = &self.prey {
            opts.extend([
                ("prey_actor", &prey.actor_opt),
                ("prey_critic", &prey.critic_opt),
            ]);
        }
        let (prey_replay, prey_replay_next) = match &self.prey {
            Some(p) => (Some((p.replay_raw().0, p.record_len())), p.replay_raw().1),
            None => (None, 0),
        };
        Ok(crate::learn::snapshot::Parts {
            cfg: &self.cfg,
            state: crate::learn::snapshot::State {
                episode: self.episode,
                total_steps: self.total_steps,
                updates: self.updates,
                rng: self.rng.state(),
                emotion: self.emotion.state(),
                replay_next,
                replay_kept: self.replay.kept(),
                prey_replay_next,
                opt_steps: opts
                    .iter()
                    .map(|(n, o)| (n.to_string(), o.steps()))
                    .collect(),
            },
            vars: self.named_vars(),
            moments: opts
                .iter()
                .map(|(n, o)| Ok((n.to_string(), o.moments()?)))
                .collect::<Result<_>>()?,
            replay: (replay, self.replay.record_len()),
            prey_replay,
        })
    }

    /// A trainer restored from [`Trainer::snapshot`] bytes: it continues exactly where the
    /// snapshotted one stood. A corrupt or mismatched snapshot is an error.
    pub fn restore(bytes: &[u8]) -> Result<Trainer> {
        let mut snap = crate::learn::snapshot::from_bytes(bytes)?;
        let mut tr = Trainer::new(snap.cfg.clone())?;
        crate::learn::checkpoint::copy_tensors(&snap.tensors, &tr.named_vars())?;
        tr.agents.actors_changed();
        if let Some(icm) = &tr.icm {
            icm.params_changed();
        }
        let st = &snap.state;
        let step_of = |name: &str| {
            st.opt_steps
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, s)| *s)
                .ok_or_else(|| crate::Error::Checkpoint(format!("no optimizer state for {name}")))
        };
        tr.agents
            .actor_opt
            .restore(&snap.moments("actor")?, step_of("actor")?)?;
        tr.agents
            .critic_opt
            .restore(&snap.moments("critic")?, step_of("critic")?)?;
        if let Some(icm) = tr.icm.as_mut() {
            icm.opt.restore(&snap.moments("icm")?, step_of("icm")?)?;
        }
        if let Some(prey) = tr.prey.as_mut() {
            for (name, opt) in [
                ("prey_actor", &mut prey.actor_opt),
                ("prey_critic", &mut prey.critic_opt),
            ] {
                opt.restore(&snap.moments(name)?, step_of(name)?)?;
            }
            let data = snap.prey_replay.take().ok_or_else(|| {
                crate::Error::Checkpoint("no replay buffer for the learned target".into())
            })?;
            prey.restore_replay(data, st.prey_replay_next)?;
        }
        tr.replay = Replay::from_raw(empty_replay(&tr.cfg), snap.replay, st.replay_next)?
            .with_kept(st.replay_kept)?;
        tr.rng = Rng::from_state(&st.rng);
        tr.emotion.restore(&st.emotion);
        tr.episode = st.episode;
        tr.total_steps = st.total_steps;
        tr.updates = st.updates;
        tr.between_episodes = true;
        Ok(tr)
    }

    /// Loads weights saved by [`Trainer::save_checkpoint`] of a same-shaped model; on any
    /// mismatch or corruption returns an error and changes nothing.
    pub fn load_checkpoint(&mut self, bytes: &[u8]) -> Result<()> {
        let (theirs, ours) = (
            crate::learn::checkpoint::read_config(bytes)?.team(),
            self.cfg.team(),
        );
        if theirs != ours {
            let same_world = (theirs.chasers, theirs.obstacles) == (ours.chasers, ours.obstacles);
            return Err(crate::Error::Checkpoint(match same_world {
                // Same world, another observation layout.
                true => format!(
                    "the model observes with task.obs_catcher = {}, this run with {}: set task.obs_catcher = {} to load it",
                    theirs.obs_catcher, ours.obs_catcher, theirs.obs_catcher
                ),
                false => format!(
                    "the model is for {} chasers and {} obstacles, this run has {} and {}: start a run with world.chasers = {} and world.obstacles = {} to load it",
                    theirs.chasers, theirs.obstacles, ours.chasers, ours.obstacles, theirs.chasers, theirs.obstacles
                ),
            }));
        }
        let loaded = crate::learn::checkpoint::load_into(bytes, &self.named_vars());
        // Even a refused checkpoint may have been read in part: never act on stale weights.
        self.agents.actors_changed();
        if let Some(icm) = &self.icm {
            icm.params_changed();
        }
        loaded
    }
}
