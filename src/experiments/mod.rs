//! Experiments over many runs: per-run curves ([`curve`]), summaries over seeds ([`summary`]),
//! the training benchmark ([`bench`]),
//! and figures ([`figures`] and one episode's paths, [`trajectory`]; native only).

pub mod bench;
pub mod curve;
#[cfg(not(target_arch = "wasm32"))]
pub mod figures;
pub mod reference;
pub mod summary;
#[cfg(not(target_arch = "wasm32"))]
pub mod trajectory;
