//! The command line: training (`train`, `compare`), evaluation, scripted rollouts, benchmarks.
//!
//! Everything here is native-only; on wasm32 this binary is an empty shell so that
//! `wasm-pack test` can build the package.

#[cfg(not(target_arch = "wasm32"))]
mod bench;
#[cfg(not(target_arch = "wasm32"))]
mod cli;
#[cfg(not(target_arch = "wasm32"))]
mod compare;
#[cfg(not(target_arch = "wasm32"))]
mod run;

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    std::process::exit(cli::main());
}

#[cfg(target_arch = "wasm32")]
fn main() {}
