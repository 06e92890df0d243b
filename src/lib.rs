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

// Each module also at the crate's root, for users (docs, tests and the CLI name them so);
// code inside the crate imports by layer (`crate::env::obs`), so its paths show the layers.
pub use env::{emotion, evaluate, frame, obs, rollout, scenario, scripted, target, world};
pub use learn::{
    adam, checkpoint, fastmlp, icm, maddpg, matmul, metrics, nets, prey, replay, snapshot, trainer,
};
pub use web::schema;
#[cfg(target_arch = "wasm32")]
pub use web::wasm;

pub use config::Config;
pub use error::{Error, Result};
