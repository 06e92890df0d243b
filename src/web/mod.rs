//! What the page shares with Rust: the frame layout, every layout as one JSON schema, and the
//! wasm handle (the only module that knows wasm-bindgen, compiled for wasm32 only).

pub mod frame;
pub mod schema;
#[cfg(target_arch = "wasm32")]
pub mod wasm;
