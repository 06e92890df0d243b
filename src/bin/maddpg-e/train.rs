//! `maddpg-e train`: one run in a folder, with a progress bar on a terminal.

use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use maddpg_e::config::{Algorithm, Config, Start};
use maddpg_e::Error;

use crate::cli::ConfigArgs;
use crate::run::{self, Existing, Outcome};

#[derive(Args)]
pub struct TrainArgs {
    /// maddpg, maddpg-icm or maddpg-e [default: --config's, else maddpg-e].
    #[arg(long)]
    algo: Option<String>,
    /// fixed1, fixed2 or random, the paper's experiments 1 and 2 [default: --config's,
    /// else fixed1].
    #[arg(long)]
    experiment: Option<String>,
    /// The run's seed [default: --config's, else 1].
    #[arg(long)]
    seed: Option<u64>,
    /// Output folder (created if missing; one that holds a run is refused).
    #[arg(long)]
    out: PathBuf,
    /// Continue the run in --out from its last checkpoint (or start it if there is none).
    #[arg(long, conflicts_with = "force")]
    resume: bool,
    /// Replace the run in --out.
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    config: ConfigArgs,
}

/// `maddpg-e train`.
pub fn run(args: TrainArgs) -> Result<i32, Error> {
    let TrainArgs {
        algo,
        experiment,
        seed,
        out,
        resume,
        force,
        config,
    } = args;
    // A run's own config.json reruns it: what the flags leave out comes from --config.
    let mut flags = Vec::new();
    if let Some(a) = &algo {
        Algorithm::parse(a)?;
        flags.push(format!("train.algorithm={a}"));
    }
    if let Some(e) = &experiment {
        Start::parse(e)?;
        flags.push(format!("task.start={e}"));
    }
    if let Some(k) = seed {
        flags.push(format!("train.seed={k}"));
    }
    let cfg = config.resolve(&flags)?;
    let existing = match (resume, force) {
        (true, _) => Existing::Resume,
        (_, true) => Existing::Replace,
        _ => Existing::Refuse,
    };
    train(cfg, &out, existing)
}

/// Trains one run to the end with a progress bar on a terminal; prints its summary line.
fn train(cfg: Config, out: &std::path::Path, existing: Existing) -> Result<i32, Error> {
    run::catch_signals();
    let bar = ProgressBar::new(cfg.train.episodes as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} episodes, {msg}, ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let progress = |n: usize, success: f64| {
        bar.set_position(n as u64);
        // The rolling success, as the page shows it beside its charts.
        bar.set_message(format!(
            "success {:.0} % (last {})",
            100.0 * success,
            run::ROLLING
        ));
    };
    let outcome = run::train_in(cfg, out, existing, &progress);
    bar.finish_and_clear();
    match outcome? {
        Outcome::Finished(summary) => {
            println!("{summary}");
            Ok(0)
        }
        Outcome::Interrupted(n) => {
            eprintln!(
                "maddpg-e: interrupted after episode {n}; checkpoint written, continue with --resume --out {}",
                out.display()
            );
            Ok(130)
        }
    }
}
