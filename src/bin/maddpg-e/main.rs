//! The command line: training (`train`, `compare`), evaluation, scripted rollouts, benchmarks.
//!
//! Everything here is native-only; on wasm32 this binary is an empty shell so that
//! `wasm-pack test` can build the package.

#[cfg(not(target_arch = "wasm32"))]
mod ablations;
#[cfg(not(target_arch = "wasm32"))]
mod bench;
#[cfg(not(target_arch = "wasm32"))]
mod cli;
#[cfg(not(target_arch = "wasm32"))]
mod compare;
#[cfg(not(target_arch = "wasm32"))]
mod eval;
#[cfg(not(target_arch = "wasm32"))]
mod gather;
#[cfg(not(target_arch = "wasm32"))]
mod map;
#[cfg(not(target_arch = "wasm32"))]
mod rollout;
#[cfg(not(target_arch = "wasm32"))]
mod run;
#[cfg(not(target_arch = "wasm32"))]
mod train;

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    // A reader that closes the pipe early (`compare --plan | head -1`) ends the process as it
    // ends `ls | head`, rather than making the next print panic with a backtrace.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to its default before any thread is started.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    std::process::exit(cli::main());
}

#[cfg(target_arch = "wasm32")]
fn main() {}
