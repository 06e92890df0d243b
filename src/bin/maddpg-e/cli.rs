//! Argument parsing and dispatch. Errors are printed as one line; the exit code is non-zero.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use maddpg_e::config::{Algorithm, Config, Criterion, Dynamics, Start};
use maddpg_e::metrics::{csv_header, MetricRow};
use maddpg_e::obs::{observe, OBS_DIM};
use maddpg_e::rng::Rng;
use maddpg_e::scenario::Scenario;
use maddpg_e::trainer::Trainer;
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
    /// Train one algorithm on one experiment; writes episodes.csv, config.json, model.safetensors.
    Train {
        /// maddpg, maddpg-icm or maddpg-e.
        #[arg(long, default_value = "maddpg-e")]
        algo: String,
        /// fixed1, fixed2 or random (the paper's experiments 1 and 2).
        #[arg(long, default_value = "fixed1")]
        experiment: String,
        /// Episodes (default: the preset's).
        #[arg(long)]
        episodes: Option<usize>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// paper (Table 2) or browser.
        #[arg(long, default_value = "paper")]
        preset: String,
        /// A JSON file of config fields to override over the preset.
        #[arg(long)]
        config: Option<PathBuf>,
        /// contain (eq. 15) or touch; default: the preset's.
        #[arg(long)]
        criterion: Option<String>,
    },
    /// Greedy evaluation of a saved model: success rate and mean search time.
    Eval {
        #[arg(long)]
        model: PathBuf,
        #[arg(long, default_value = "fixed1")]
        experiment: String,
        #[arg(long, default_value_t = 100)]
        episodes: usize,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// contain or touch; default: the model's config.
        #[arg(long)]
        criterion: Option<String>,
    },
    /// Measure update rounds per second (all critics, actors and target updates).
    BenchUpdate {
        #[arg(long, default_value_t = 1024)]
        batch: usize,
        #[arg(long, default_value_t = 200)]
        rounds: usize,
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
        Command::Train {
            algo,
            experiment,
            episodes,
            seed,
            out,
            preset,
            config,
            criterion,
        } => {
            let mut cfg = Config::preset(&preset)?;
            if let Some(path) = &config {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    Error::Input(format!("cannot read --config {}: {e}", path.display()))
                })?;
                cfg = cfg.merge_json(&text)?;
            }
            cfg.train.algorithm = Algorithm::parse(&algo)?;
            cfg.task.start = Start::parse(&experiment)?;
            cfg.train.seed = seed;
            if let Some(n) = episodes {
                cfg.train.episodes = n;
            }
            if let Some(c) = criterion {
                cfg.task.criterion = parse_criterion(&c)?;
            }
            cfg.validate()?;
            train(cfg, &out)
        }
        Command::Eval {
            model,
            experiment,
            episodes,
            seed,
            criterion,
        } => {
            let bytes = std::fs::read(&model).map_err(|e| {
                Error::Input(format!("cannot read --model {}: {e}", model.display()))
            })?;
            let mut cfg = maddpg_e::checkpoint::read_config(&bytes)?;
            cfg.task.start = Start::parse(&experiment)?;
            if let Some(c) = criterion {
                cfg.task.criterion = parse_criterion(&c)?;
            }
            let mut tr = Trainer::new(cfg)?;
            tr.load_checkpoint(&bytes)?;
            let ev = tr.evaluate(episodes, seed, false)?;
            println!(
                "{}",
                serde_json::json!({
                    "model": model.display().to_string(),
                    "experiment": experiment,
                    "criterion": format!("{:?}", tr.cfg.task.criterion).to_lowercase(),
                    "episodes": episodes,
                    "seed": seed,
                    "success_rate": ev.successes as f64 / episodes.max(1) as f64,
                    "mean_search_time": ev.mean_search_time,
                })
            );
            Ok(())
        }
        Command::BenchUpdate { batch, rounds } => bench_update(batch, rounds),
    }
}

fn parse_criterion(name: &str) -> Result<Criterion, Error> {
    match name {
        "contain" => Ok(Criterion::Contain),
        "touch" => Ok(Criterion::Touch),
        other => Err(Error::Input(format!(
            "--criterion = {other} is not one of contain, touch"
        ))),
    }
}

/// Success rate (score > 0) of a slice of rows.
fn success_rate(rows: &[MetricRow]) -> f64 {
    if rows.is_empty() {
        return f64::NAN;
    }
    rows.iter().filter(|r| r.score > 0.0).count() as f64 / rows.len() as f64
}

/// Trains to the end, writing rows as they come so that an interrupted run keeps them.
fn train(cfg: Config, out: &Path) -> Result<(), Error> {
    let io = |what: &str, e: std::io::Error| {
        Error::Input(format!(
            "cannot write {what} in --out {}: {e}",
            out.display()
        ))
    };
    std::fs::create_dir_all(out).map_err(|e| io("the folder", e))?;
    std::fs::write(out.join("config.json"), cfg.to_json() + "\n")
        .map_err(|e| io("config.json", e))?;
    let csv = std::fs::File::create(out.join("episodes.csv")).map_err(|e| io("episodes.csv", e))?;
    let mut csv = std::io::BufWriter::new(csv);
    writeln!(csv, "{}", csv_header()).map_err(|e| io("episodes.csv", e))?;

    let episodes = cfg.train.episodes;
    let bar = ProgressBar::new(episodes as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} episodes, {msg}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    let t0 = Instant::now();
    let mut tr = Trainer::new(cfg)?;
    let mut all: Vec<MetricRow> = Vec::with_capacity(episodes);
    while !tr.finished() {
        tr.run(1000)?;
        let rows = tr.take_rows();
        for r in &rows {
            writeln!(csv, "{}", r.csv_line()).map_err(|e| io("episodes.csv", e))?;
        }
        all.extend(rows);
        let recent = &all[all.len().saturating_sub(100)..];
        bar.set_position(all.len() as u64);
        bar.set_message(format!(
            "success (last 100) {:.0} %",
            100.0 * success_rate(recent)
        ));
    }
    csv.flush().map_err(|e| io("episodes.csv", e))?;
    bar.finish_and_clear();
    let bytes = tr.save_checkpoint()?;
    std::fs::write(out.join("model.safetensors"), bytes).map_err(|e| io("model.safetensors", e))?;
    let secs = t0.elapsed().as_secs_f64();
    let first = &all[..all.len().min(300)];
    let last = &all[all.len().saturating_sub(500)..];
    let mean = |f: fn(&MetricRow) -> f64| all.iter().map(f).sum::<f64>() / all.len().max(1) as f64;
    println!(
        "{}",
        serde_json::json!({
            "out": out.display().to_string(),
            "algorithm": tr.cfg.train.algorithm.name(),
            "experiment": tr.cfg.task.start.name(),
            "criterion": format!("{:?}", tr.cfg.task.criterion).to_lowercase(),
            "seed": tr.cfg.train.seed,
            "episodes": all.len(),
            "success_first_300": success_rate(first),
            "success_last_500": success_rate(last),
            "mean_return_ext": mean(|r| r.return_ext),
            "mean_return_total": mean(|r| r.return_total),
            "mean_score": mean(|r| r.score),
            "mean_search_time": mean(|r| r.search_time),
            "env_steps": tr.total_steps(),
            "update_rounds": tr.updates(),
            "seconds": (secs * 10.0).round() / 10.0,
        })
    );
    Ok(())
}

/// Update rounds per second at `batch`, on a buffer of random transitions.
fn bench_update(batch: usize, rounds: usize) -> Result<(), Error> {
    use maddpg_e::replay::{Replay, Transition};
    let cfg = Config::default();
    let mut rng = Rng::new(1);
    let mut agents = maddpg_e::maddpg::Maddpg::new(&cfg.train, &mut rng)?;
    let mut rb = Replay::new(10_000);
    let mut o = vec![0f32; N_CHASERS * OBS_DIM];
    let mut a = vec![0f32; N_CHASERS * 2];
    let mut r = vec![0f32; N_CHASERS];
    let mut n = vec![0f32; N_CHASERS * OBS_DIM];
    for _ in 0..10_000 {
        rng.fill_uniform(&mut o, 1.0);
        rng.fill_uniform(&mut a, 1.0);
        rng.fill_uniform(&mut r, 1.0);
        rng.fill_uniform(&mut n, 1.0);
        rb.push(&Transition {
            obs: &o,
            act: &a,
            rew: &r,
            next_obs: &n,
            terminated: false,
        });
    }
    let warm = rb.sample(batch, &mut rng);
    agents.update(&warm)?;
    let t0 = Instant::now();
    for _ in 0..rounds {
        let b = rb.sample(batch, &mut rng);
        agents.update(&b)?;
    }
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "{{\"batch\": {batch}, \"rounds\": {rounds}, \"seconds\": {secs:.3}, \"rounds_per_second\": {:.1}}}",
        rounds as f64 / secs
    );
    Ok(())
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
