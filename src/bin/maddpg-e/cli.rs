//! Argument parsing and dispatch, one file per command (`rollout.rs`, `train.rs`, `compare.rs`,
//! `eval.rs`, `bench.rs`, `map.rs`, `ablations.rs`). Errors are printed as one line; the exit
//! code is non-zero.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use maddpg_e::config::{Config, ConfigPatch, Criterion};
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
    Rollout(crate::rollout::RolloutArgs),

    Train(crate::train::TrainArgs),

    Compare(crate::compare::CompareArgs),

    Eval(crate::eval::EvalArgs),

    Bench(crate::bench::BenchArgs),

    /// Issue 30's map from its gathered cells (results/map-*): the page's index and table.
    Map(crate::map::MapArgs),

    /// The ablation table of docs/RESULTS.md: each arm against the baseline's same algorithm.
    Ablations(crate::ablations::AblationsArgs),
}

/// How a run's config is made: the preset, then --config, then the flags, then each --set.
#[derive(Args, Clone, Debug)]
pub(crate) struct ConfigArgs {
    /// Episodes (default: the preset's).
    #[arg(long)]
    pub(crate) episodes: Option<usize>,
    /// paper (Table 2), browser (what the page trains) or touch (the browser preset before the
    /// task issue's calibration).
    #[arg(long, default_value = "paper")]
    pub(crate) preset: String,
    /// A JSON file of config fields to override over the preset.
    #[arg(long)]
    pub(crate) config: Option<PathBuf>,
    /// Learn from the scripted `wait` team (demonstrations, cloning, DAgger labels): not in the
    /// paper, and in no preset; config.json shows every field it sets.
    #[arg(long)]
    pub(crate) teacher: bool,
    /// contain (eq. 15) or touch; default: the preset's.
    #[arg(long)]
    pub(crate) criterion: Option<String>,
    /// One config field, as key.path=value (task.criterion=contain); may be repeated.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(crate) sets: Vec<String>,
}

impl ConfigArgs {
    /// The preset with `--config` over it, then `--teacher`, then `flags` (each `key.path=value`, from the
    /// command's own options), `--episodes`, `--criterion` and the `--set`s, later over earlier;
    /// validated once, so that fields that bound each other may come in any order.
    pub(crate) fn resolve(&self, flags: &[String]) -> Result<Config, Error> {
        let cfg = Config::preset(&self.preset)?;
        let mut patch = ConfigPatch::default();
        if let Some(path) = &self.config {
            let text = std::fs::read_to_string(path).map_err(|e| {
                Error::Input(format!("cannot read --config {}: {e}", path.display()))
            })?;
            patch.json(&text)?;
        }
        if self.teacher {
            patch.json(&maddpg_e::config::teacher_patch().to_string())?;
        }
        for f in flags {
            patch.set(f)?;
        }
        if let Some(n) = self.episodes {
            patch.set(&format!("train.episodes={n}"))?;
        }
        if let Some(c) = &self.criterion {
            parse_criterion(c)?;
            patch.set(&format!("task.criterion={c}"))?;
        }
        for s in &self.sets {
            patch.set(s)?;
        }
        cfg.apply(&patch)
    }
}

/// Runs the command line and returns the process exit code.
pub fn main() -> i32 {
    // candle on several threads is slower for nets this small, and with RAYON_NUM_THREADS unset
    // it re-reads /proc/cpuinfo on every matmul: pin to one thread before candle is first used.
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        std::env::set_var("RAYON_NUM_THREADS", "1");
    }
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
            // A first line that ends in a colon names what it means on the next one
            // ("the following required arguments were not provided:" / "  --model <MODEL>").
            let text = e.to_string();
            let mut lines = text.lines().filter(|l| !l.trim().is_empty());
            let mut first = lines
                .next()
                .unwrap_or("bad arguments")
                .trim_start_matches("error: ")
                .to_string();
            if first.ends_with(':') {
                if let Some(next) = lines.next() {
                    first = format!("{first} {}", next.trim());
                }
            }
            eprintln!("maddpg-e: {first} (see --help)");
            return 2;
        }
    };
    match run(cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("maddpg-e: {e}");
            1
        }
    }
}

fn run(cmd: Command) -> Result<i32, Error> {
    match cmd {
        Command::Rollout(a) => crate::rollout::run(a),
        Command::Train(a) => crate::train::run(a),
        Command::Compare(a) => crate::compare::run(a),
        Command::Eval(a) => crate::eval::run(a),
        Command::Bench(a) => crate::bench::run(a),
        Command::Map(a) => crate::map::run(a),
        Command::Ablations(a) => crate::ablations::run(a),
    }
}

pub(crate) fn parse_criterion(name: &str) -> Result<Criterion, Error> {
    match name {
        "contain" => Ok(Criterion::Contain),
        "touch" => Ok(Criterion::Touch),
        other => Err(Error::Input(format!(
            "--criterion = {other} is not one of contain, touch"
        ))),
    }
}
