//! Argument parsing and dispatch. Errors are printed as one line; the exit code is non-zero.

use std::io::Read;
use std::time::Instant;

use clap::{Parser, Subcommand};

use maddpg_e::config::{Config, Dynamics};
use maddpg_e::obs::{observe, OBS_DIM};
use maddpg_e::rng::Rng;
use maddpg_e::scenario::Scenario;
use maddpg_e::world::N_CHASERS;
use maddpg_e::Error;

#[derive(Parser)]
#[command(
    name = "maddpg-e",
    version,
    about = "MADDPG-E: the paper's experiments from the command line"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Play a scripted episode from a JSON file ("-" for stdin) and print the steps as JSON.
    Rollout {
        #[arg(long)]
        input: String,
    },
    /// Measure environment steps per second (full step with rewards and observations).
    BenchEnv {
        /// Steps to time.
        #[arg(long, default_value_t = 2_000_000)]
        steps: u64,
        /// paper or mpe.
        #[arg(long, default_value = "paper")]
        dynamics: String,
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

/// Runs the command line and returns the process exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind::*;
            if matches!(
                e.kind(),
                DisplayHelp | DisplayVersion | DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return 0;
            }
            // clap's first line is the error itself; the usage block follows on later lines.
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("bad arguments");
            eprintln!(
                "maddpg-e: {} (see --help)",
                first.trim_start_matches("error: ")
            );
            return 2;
        }
    };
    match run(cli.command) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("maddpg-e: {e}");
            1
        }
    }
}

fn run(cmd: Command) -> Result<(), Error> {
    match cmd {
        Command::Rollout { input } => {
            let text = if input == "-" {
                let mut s = String::new();
                std::io::stdin().read_to_string(&mut s)?;
                s
            } else {
                std::fs::read_to_string(&input)
                    .map_err(|e| Error::Input(format!("cannot read --input {input}: {e}")))?
            };
            let out = maddpg_e::rollout::run_json(&text)?;
            println!(
                "{}",
                serde_json::to_string(&out).expect("rollout output serialises")
            );
            Ok(())
        }
        Command::BenchEnv {
            steps,
            dynamics,
            seed,
        } => bench_env(steps, &dynamics, seed),
    }
}

/// Steps the default task with random chaser actions, observing every step, and prints
/// steps per second.
fn bench_env(steps: u64, dynamics: &str, seed: u64) -> Result<(), Error> {
    let mut cfg = Config::default();
    cfg.world.dynamics = match dynamics {
        "paper" => Dynamics::Paper,
        "mpe" => Dynamics::Mpe,
        other => {
            return Err(Error::Input(format!(
                "--dynamics = {other} is not one of paper, mpe"
            )))
        }
    };
    cfg.task.start = maddpg_e::config::Start::Random;
    let mut rng = Rng::new(seed);
    let mut sc = Scenario::new(&cfg);
    sc.reset(&mut rng);
    let mut obs = vec![0.0f32; N_CHASERS * OBS_DIM];
    let mut checksum = 0.0f64;
    let t0 = Instant::now();
    for _ in 0..steps {
        let a: [[f64; 2]; N_CHASERS] =
            std::array::from_fn(|_| [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)]);
        let out = sc.step(&a, None, &mut rng);
        observe(&sc, &mut obs);
        checksum += out.rewards[0].extrinsic() + obs[3] as f64;
        if out.terminated || out.truncated {
            sc.reset(&mut rng);
        }
    }
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "{{\"dynamics\": \"{dynamics}\", \"steps\": {steps}, \"seconds\": {secs:.4}, \"steps_per_second\": {:.0}, \"checksum\": {checksum:.3}}}",
        steps as f64 / secs
    );
    Ok(())
}
