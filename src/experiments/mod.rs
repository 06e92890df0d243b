//! Experiments over many runs: per-run curves ([`curve`]), summaries over seeds ([`summary`]),
//! and figures ([`figures`], native only).

pub mod curve;
#[cfg(not(target_arch = "wasm32"))]
pub mod figures;
pub mod reference;
pub mod summary;
