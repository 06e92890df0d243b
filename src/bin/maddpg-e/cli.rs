//! Argument parsing and dispatch. Errors are printed as one line; the exit code is non-zero.

use std::io::Read;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use maddpg_e::config::{Algorithm, Config, ConfigPatch, Criterion, Start};
use maddpg_e::trainer::Trainer;
use maddpg_e::Error;

use crate::compare::{self, Request};
use crate::run::{self, Existing, Outcome};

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
    /// Train one algorithm on one experiment; writes episodes.csv, config.json, checkpoints,
    /// then model.safetensors, curve.csv and summary.json.
    Train {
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
    },
    /// Train several algorithms on several seeds of one experiment, then summarise them with
    /// error bars and figures (or print the runs as a plan, or gather a folder's runs).
    Compare {
        /// fixed1, fixed2 or random.
        #[arg(long, default_value = "fixed1")]
        experiment: String,
        /// Seeds: 1-5, 11,12,13 or 1-3,7.
        #[arg(long, default_value = "1-5")]
        seeds: String,
        /// Algorithms, comma-separated (default: all three).
        #[arg(long, default_value = "maddpg-e,maddpg-icm,maddpg")]
        algos: String,
        /// The comparison's folder: DIR/<algo>/seed<k>/ per run, summary and figures in DIR.
        #[arg(long, required_unless_present_any = ["resume", "gather"])]
        out: Option<PathBuf>,
        /// Runs at a time (default: the number of cores; each run uses one thread).
        #[arg(long)]
        jobs: Option<usize>,
        /// Continue the comparison in DIR: finished runs are kept, the others resume.
        #[arg(long, value_name = "DIR", conflicts_with_all = ["gather", "plan", "out"])]
        resume: Option<PathBuf>,
        /// Print one `train ... --resume` line per run (for GNU parallel or a Slurm array) instead
        /// of running them; `--gather DIR` summarises them afterwards.
        #[arg(long, conflicts_with = "gather")]
        plan: bool,
        /// Build the summary and figures from the runs in DIR that have finished.
        #[arg(long, value_name = "DIR", conflicts_with = "out")]
        gather: Option<PathBuf>,
        /// Replace the comparison in --out.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        config: ConfigArgs,
    },
    /// Greedy evaluation of a saved model, or of a scripted team: success rate, mean search
    /// time, and how many catches had two chasers within 0.3 of the target.
    Eval {
        #[arg(long, required_unless_present = "policy", conflicts_with = "policy")]
        model: Option<PathBuf>,
        /// A scripted team instead of a model: still (every chaser brakes and stands), greedy
        /// (straight at the target), encircle, nearest (the nearest chaser goes in, the
        /// others stand), gather (nearest, then the others come in once the catcher is within
        /// 0.3) or wait (gather,
        /// with the catcher standing off at 0.3 until a holder is within 0.28).
        #[arg(long)]
        policy: Option<String>,
        /// With --policy: the preset whose task is played (paper, browser or touch).
        #[arg(long, default_value = "paper", requires = "policy")]
        preset: String,
        /// One config field, as key.path=value; may be repeated. With --model it overrides the
        /// model's own config for this evaluation (the reward or the task it is judged on).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        #[arg(long, default_value = "fixed1")]
        experiment: String,
        #[arg(long, default_value_t = 100)]
        episodes: usize,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// contain or touch; default: the model's config.
        #[arg(long)]
        criterion: Option<String>,
        /// Also draw the first episode's paths (the paper's Figures 4 and 8) into FIGURE.svg,
        /// and write its steps (positions, speeds, distances) to FIGURE.csv.
        #[arg(long, value_name = "FIGURE")]
        figure: Option<PathBuf>,
    },
    /// The training benchmark: env steps/s, update rounds/s at batch 1024 and 256, the actors'
    /// latency and one browser-preset episode (the same workload as the wasm build's).
    Bench {
        /// Print the results as one JSON object.
        #[arg(long)]
        json: bool,
        /// Multiplies every workload (1.0: a few seconds per part).
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
        /// Also write the JSON to this file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// One part alone, one JSON line: `update` (rounds/s at --batch over --rounds, on
        /// --engine), `env` (--steps environment steps of --dynamics, against MPE2's) or
        /// `scaling` (env steps/s, update rounds/s and act latency for 2 to 8 chasers, one
        /// line per count, at --scale).
        #[arg(long, value_name = "PART")]
        only: Option<String>,
        /// With --only update.
        #[arg(long, default_value_t = 1024)]
        batch: usize,
        /// With --only update.
        #[arg(long, default_value_t = 200)]
        rounds: usize,
        /// With --only update: fast or candle.
        #[arg(long, default_value = "fast")]
        engine: String,
        /// With --only env: steps to time.
        #[arg(long, default_value_t = 2_000_000)]
        steps: u64,
        /// With --only env: paper or mpe.
        #[arg(long, default_value = "paper")]
        dynamics: String,
        /// With --only env.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

/// How a run's config is made: the preset, then --config, then the flags, then each --set.
#[derive(Args, Clone, Debug)]
struct ConfigArgs {
    /// Episodes (default: the preset's).
    #[arg(long)]
    episodes: Option<usize>,
    /// paper (Table 2), browser (what the page trains) or touch (the browser preset before the
    /// task issue's calibration).
    #[arg(long, default_value = "paper")]
    preset: String,
    /// A JSON file of config fields to override over the preset.
    #[arg(long)]
    config: Option<PathBuf>,
    /// contain (eq. 15) or touch; default: the preset's.
    #[arg(long)]
    criterion: Option<String>,
    /// One config field, as key.path=value (task.criterion=contain); may be repeated.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

impl ConfigArgs {
    /// The preset with `--config` over it, then `flags` (each `key.path=value`, from the
    /// command's own options), `--episodes`, `--criterion` and the `--set`s, later over earlier;
    /// validated once, so that fields that bound each other may come in any order.
    fn resolve(&self, flags: &[String]) -> Result<Config, Error> {
        let cfg = Config::preset(&self.preset)?;
        let mut patch = ConfigPatch::default();
        if let Some(path) = &self.config {
            let text = std::fs::read_to_string(path).map_err(|e| {
                Error::Input(format!("cannot read --config {}: {e}", path.display()))
            })?;
            patch.json(&text)?;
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

/// `cfg` with eval's `--set`s made at once and validated once (as `ConfigArgs::resolve` does),
/// so that fields that bound each other may come in any order.
fn with_sets(cfg: &Config, sets: &[String]) -> Result<Config, Error> {
    let mut patch = ConfigPatch::default();
    for s in sets {
        patch.set(s)?;
    }
    cfg.apply(&patch)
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
            Ok(0)
        }
        Command::Train {
            algo,
            experiment,
            seed,
            out,
            resume,
            force,
            config,
        } => {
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
        Command::Compare {
            experiment,
            seeds,
            algos,
            out,
            jobs,
            resume,
            plan,
            gather,
            force,
            config,
        } => {
            let jobs =
                jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
            if jobs == 0 {
                return Err(Error::Input(
                    "--jobs = 0: at least one run must go at a time".into(),
                ));
            }
            if let Some(dir) = gather {
                compare::gather(&dir)?;
                return Ok(0);
            }
            if let Some(dir) = resume {
                let req = Request::load(&dir)?;
                return compare::run_local(&req, &dir, jobs, Existing::Resume);
            }
            let out = out.expect("clap requires --out here");
            Start::parse(&experiment)?;
            let cfg = config.resolve(&[format!("task.start={experiment}")])?;
            let req = Request {
                experiment,
                episodes: cfg.train.episodes,
                seeds: compare::parse_seeds(&seeds)?,
                algos: compare::parse_algos(&algos)?,
                preset: config.preset.clone(),
                config: cfg,
            };
            let existing = if force {
                Existing::Replace
            } else {
                Existing::Refuse
            };
            if plan {
                for line in compare::plan(&req, &out, existing)? {
                    println!("{line}");
                }
                return Ok(0);
            }
            compare::run_local(&req, &out, jobs, existing)
        }
        Command::Eval {
            model,
            policy,
            preset,
            sets,
            experiment,
            episodes,
            seed,
            criterion,
            figure,
        } => {
            let frames = figure.is_some();
            let (ev, cfg, what) = match (model, policy) {
                (Some(model), _) => {
                    let bytes = std::fs::read(&model).map_err(|e| {
                        Error::Input(format!("cannot read --model {}: {e}", model.display()))
                    })?;
                    let mut cfg = maddpg_e::checkpoint::read_config(&bytes)?;
                    cfg.task.start = Start::parse(&experiment)?;
                    if let Some(c) = criterion {
                        cfg.task.criterion = parse_criterion(&c)?;
                    }
                    let cfg = with_sets(&cfg, &sets)?;
                    let mut tr = Trainer::new(cfg)?;
                    tr.load_checkpoint(&bytes)?;
                    let ev = tr.evaluate(episodes, seed, frames)?;
                    (ev, tr.cfg, ("model", model.display().to_string()))
                }
                (None, Some(name)) => {
                    let policy = maddpg_e::scripted::Policy::parse(&name)?;
                    let mut cfg = Config::preset(&preset)?;
                    cfg.task.start = Start::parse(&experiment)?;
                    if let Some(c) = criterion {
                        cfg.task.criterion = parse_criterion(&c)?;
                    }
                    let cfg = with_sets(&cfg, &sets)?;
                    let ev =
                        maddpg_e::evaluate::evaluate(&cfg, episodes, seed, frames, |sc, _| {
                            Ok(policy.actions(sc))
                        })?;
                    (ev, cfg, ("policy", name))
                }
                (None, None) => unreachable!("clap requires --model or --policy"),
            };
            if let Some(base) = &figure {
                let title = match what.0 {
                    "model" => format!(
                        "{} seed {}, {experiment}, seed {seed}",
                        cfg.train.algorithm.name(),
                        cfg.train.seed
                    ),
                    _ => format!("{} team, {experiment}, seed {seed}", what.1),
                };
                for f in maddpg_e::experiments::trajectory::write(
                    &ev.frames,
                    cfg.team(),
                    cfg.world.arena_half,
                    &title,
                    base,
                )? {
                    eprintln!("eval: wrote {}", f.display());
                }
            }
            println!(
                "{}",
                serde_json::json!({
                    what.0: what.1,
                    "experiment": experiment,
                    "criterion": format!("{:?}", cfg.task.criterion).to_lowercase(),
                    "episodes": episodes,
                    "seed": seed,
                    "success_rate": ev.success_rate(),
                    "mean_search_time": ev.mean_search_time,
                    "mean_return": ev.mean_return,
                    "mean_return_terms": {
                        "distance": ev.mean_parts.distance,
                        "r1_search": ev.mean_parts.search,
                        "r2_obstacle": ev.mean_parts.obstacle,
                        "r3_crowd": ev.mean_parts.crowd,
                        "r4_bound": ev.mean_parts.bound,
                    },
                    "team_catch_share": if ev.successes > 0 {
                        ev.team_catches as f64 / ev.successes as f64
                    } else {
                        f64::NAN
                    },
                })
            );
            Ok(0)
        }
        Command::Bench {
            json,
            scale,
            out,
            only,
            batch,
            rounds,
            engine,
            steps,
            dynamics,
            seed,
        } => {
            if !(scale.is_finite() && scale > 0.0 && scale <= 100.0) {
                return Err(Error::Input(format!(
                    "--scale = {scale} is outside (0, 100]"
                )));
            }
            match only.as_deref() {
                None => {}
                Some("update") => {
                    return crate::bench::bench_update(batch, rounds, &engine).map(|_| 0)
                }
                Some("env") => return crate::bench::bench_env(steps, &dynamics, seed).map(|_| 0),
                Some("scaling") => {
                    let t0 = std::time::Instant::now();
                    let clock = move || t0.elapsed().as_secs_f64();
                    let counts: Vec<usize> = (2..=maddpg_e::world::MAX_CHASERS).collect();
                    for row in maddpg_e::experiments::bench::scaling(&clock, scale, &counts)? {
                        println!("{row}");
                    }
                    return Ok(0);
                }
                Some(other) => {
                    return Err(Error::Input(format!(
                        "--only = {other} is not one of update, env, scaling"
                    )))
                }
            }
            let t0 = std::time::Instant::now();
            let clock = move || t0.elapsed().as_secs_f64();
            let mut v = maddpg_e::experiments::bench::run(&clock, scale)?;
            v["target"] = serde_json::json!("native");
            if let Some(path) = &out {
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir)?;
                }
                std::fs::write(path, v.to_string() + "\n").map_err(|e| {
                    Error::Input(format!("cannot write --out {}: {e}", path.display()))
                })?;
            }
            if json {
                println!("{v}");
            } else {
                let r = &v["update_rounds_per_s"];
                println!(
                    "env {:.0} steps/s; update rounds/s {:.1} (batch 1024), {:.1} (batch 256); act {:.1} us; browser episode {:.1} ms; ICM bonus {:.1} us ({:.1} us on candle), update {:.1} ms ({:.1} ms on candle)",
                    v["env_steps_per_s"].as_f64().unwrap_or(f64::NAN),
                    r["1024"].as_f64().unwrap_or(f64::NAN),
                    r["256"].as_f64().unwrap_or(f64::NAN),
                    v["act_us"].as_f64().unwrap_or(f64::NAN),
                    v["episode_ms"].as_f64().unwrap_or(f64::NAN),
                    v["icm_bonus_us"].as_f64().unwrap_or(f64::NAN),
                    v["icm_bonus_candle_us"].as_f64().unwrap_or(f64::NAN),
                    v["icm_update_ms"].as_f64().unwrap_or(f64::NAN),
                    v["icm_update_candle_ms"].as_f64().unwrap_or(f64::NAN),
                );
            }
            Ok(0)
        }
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
