//! MADDPG-E: multi-agent DDPG with emotional intrinsic motivation (Zhang et al., Applied
//! Sciences 13(21):11951, 2023), on a target-search world after MPE's predator-prey.
//!
//! The data path reads in one direction: [`world`] (physics) -> [`scenario`] (the task:
//! starts, target, rewards, success) -> [`obs`] (what chasers see) -> [`emotion`] (eqs. 10-14)
//! -> the learners -> metrics -> the wasm worker -> the page. Only [`wasm`] knows wasm-bindgen.
//! The folders follow it: [`env`], then [`learn`] and [`experiments`], with [`web`] at the edge.

// Grouped by layer (STYLE.md "When it grows"): env -> learn -> experiments, and web at the edge.
pub mod config;
pub mod env;
pub mod error;
pub mod experiments;
pub mod learn;
pub mod rng;
pub mod web;

// Each module also at the crate's root, where every path in the docs, tests and CLI names it.
pub use env::{emotion, evaluate, obs, rollout, scenario, scripted, world};
pub use learn::{
    adam, checkpoint, fastmlp, icm, maddpg, metrics, nets, prey, replay, snapshot, trainer,
};
#[cfg(target_arch = "wasm32")]
pub use web::wasm;
pub use web::{frame, schema};

pub use config::Config;
pub use error::{Error, Result};
