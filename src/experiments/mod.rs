//! Experiments over many runs: per-run curves ([`curve`]), summaries over seeds ([`summary`],
//! with the field's statistics in [`stats`] and [`field`], the learners' windows in [`windows`]),
//! the training benchmark ([`bench`]),
//! and figures ([`figures`] and one episode's paths, [`trajectory`]; native only).

pub mod bench;
pub mod curve;
pub mod field;
#[cfg(not(target_arch = "wasm32"))]
pub mod figures;
pub mod reference;
pub mod stats;
pub mod summary;
#[cfg(not(target_arch = "wasm32"))]
pub mod trajectory;
pub mod windows;
