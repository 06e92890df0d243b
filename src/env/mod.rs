//! The environment layer: the world's physics, the target-search task on it, what the chasers
//! observe, the emotion module's eqs. 10-14, scripted episodes and teams, and greedy evaluation
//! with any way to act. Nothing here knows a network.

pub mod emotion;
pub mod evaluate;
pub mod frame;
pub mod obs;
pub mod rollout;
pub mod scenario;
pub mod scripted;
pub mod target;
pub mod world;
