//! The learning layer: networks and their hand-written passes, Adam, the replay buffer, MADDPG's
//! update, the curiosity module, the learned target, the training loop,
//! checkpoints, snapshots and the per-episode metric rows. It reads the environment layer,
//! never the other way round.

pub mod adam;
pub mod checkpoint;
pub mod fastmlp;
pub mod icm;
pub mod maddpg;
pub mod matmul;
pub mod metrics;
pub mod nets;
pub mod prey;
pub mod replay;
pub mod snapshot;
pub mod trainer;
