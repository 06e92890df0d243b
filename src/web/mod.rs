//! The edge to the page: every layout shared with JavaScript as one JSON schema (the frame layout
//! itself is `env::frame`, which evaluation and training fill), and the wasm handle (the only
//! module that knows wasm-bindgen, compiled for wasm32 only).

pub mod schema;
#[cfg(target_arch = "wasm32")]
pub mod wasm;
