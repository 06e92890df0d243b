//! MADDPG-E: multi-agent DDPG with emotional intrinsic motivation (Zhang et al., Applied
//! Sciences 13(21):11951, 2023), on a target-search world after MPE's predator-prey.
//!
//! The data path reads in one direction: [`world`] (physics) -> [`scenario`] (the task:
//! starts, target, rewards, success) -> [`obs`] (what chasers see) -> [`emotion`] (eqs. 10-14)
//! -> the learners -> metrics -> the wasm worker -> the page. Only [`wasm`] knows wasm-bindgen.

pub mod adam;
pub mod checkpoint;
pub mod config;
pub mod emotion;
pub mod error;
pub mod evaluate;
pub mod experiments;
pub mod fastmlp;
pub mod frame;
pub mod icm;
pub mod maddpg;
pub mod metrics;
pub mod nets;
pub mod obs;
pub mod prey;
pub mod replay;
pub mod rng;
pub mod rollout;
pub mod scenario;
pub mod schema;
pub mod scripted;
pub mod snapshot;
pub mod trainer;
pub mod world;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use config::Config;
pub use error::{Error, Result};
