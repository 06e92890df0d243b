//! Experiments over many runs: per-run curves ([`curve`]), summaries over seeds ([`summary`],
//! with the field's statistics in [`stats`] and [`field`], the learners' windows in [`windows`],
//! what the emotion module did in [`emotion_blocks`], issue 30's map in [`map`], the ablation
//! table in [`ablation`]),
//! the training benchmark ([`bench`], its roofline in [`roofline`]),
//! and figures ([`figures`] and one episode's paths, [`trajectory`]; native only).

pub mod ablation;
pub mod bench;
pub mod curve;
pub mod emotion_blocks;
pub mod field;
#[cfg(not(target_arch = "wasm32"))]
pub mod figures;
pub mod map;
pub mod reference;
pub mod roofline;
pub mod stats;
pub mod summary;
#[cfg(not(target_arch = "wasm32"))]
pub mod trajectory;
pub mod windows;
