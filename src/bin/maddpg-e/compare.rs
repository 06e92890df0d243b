//! `maddpg-e compare`: every (algorithm, seed) of one experiment, J runs at a time, then the
//! summary and figures; `--resume DIR` continues one, `--plan` prints the runs as `train`
//! lines for GNU parallel or a Slurm array, `--gather DIR` summarises whatever has finished.
//!
//! A comparison folder holds `compare.json` (what was asked: experiment, episodes, seeds,
//! algorithms, the resolved config), `config.json` (that config alone, which the planned lines
//! read), one run folder per `<algo>/seed<k>` (see `run.rs`), and after gathering
//! `summary.csv`, `runs.csv`, `summary.md` and the figures.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use clap::Args;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};

use maddpg_e::config::{Algorithm, Config, Start};
use maddpg_e::Error;

use crate::cli::ConfigArgs;
use crate::gather::gather;
use crate::run::{self, Existing, Outcome};

/// What a comparison runs; saved as `compare.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Request {
    pub experiment: String,
    pub episodes: usize,
    pub seeds: Vec<u64>,
    pub algos: Vec<String>,
    pub preset: String,
    /// The resolved config (preset, `--config`, `--set`) that every run starts from. Read
    /// through [`Config::from_json`], so that an earlier request naming a retired option at its
    /// neutral value still reads.
    #[serde(deserialize_with = "config_from_json")]
    pub config: Config,
}

fn config_from_json<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Config, D::Error> {
    let v = serde_json::Value::deserialize(d)?;
    Config::from_json(&v.to_string()).map_err(serde::de::Error::custom)
}

/// The paper's order: MADDPG-E, MADDPG-ICM, MADDPG.
pub const ALL_ALGOS: [&str; 3] = ["maddpg-e", "maddpg-icm", "maddpg"];

/// The map's control arm (issue 30): plain MADDPG whose critics count r_e twice
/// (`reward.env_gain` doubled), what MADDPG-E learns from when eq. 13's C is 1.
pub const CONTROL: &str = "maddpg-2re";

/// What `--algos` may name: the three algorithms, then the control.
pub const ALL_ARMS: [&str; 4] = ["maddpg-e", "maddpg-icm", "maddpg", CONTROL];

/// An arm's algorithm, and the factor on `reward.env_gain` (2 for the control, else 1).
fn arm(name: &str) -> Result<(Algorithm, f64), Error> {
    match name {
        CONTROL => Ok((Algorithm::Maddpg, 2.0)),
        other => Ok((Algorithm::parse(other)?, 1.0)),
    }
}

/// `1-5`, `11,12,13`, or a mix (`1-3,7`): distinct seeds in the order given.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, Error> {
    let bad = |part: &str, why: &str| {
        Error::Input(format!(
            "--seeds {text}: `{part}` {why} (write 1-5, 11,12,13 or 1-3,7)"
        ))
    };
    let num = |p: &str, whole: &str| {
        p.trim()
            .parse::<u64>()
            .map_err(|_| bad(whole, "is not a seed (a whole number from 0)"))
    };
    let mut out = Vec::new();
    for part in text.split(',') {
        let seeds: Vec<u64> = match part.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (num(a, part)?, num(b, part)?);
                if a > b {
                    return Err(bad(part, "runs backwards"));
                }
                if b - a >= 10_000 {
                    return Err(bad(part, "has more than 10,000 seeds"));
                }
                (a..=b).collect()
            }
            None => vec![num(part, part)?],
        };
        for s in seeds {
            if out.contains(&s) {
                return Err(bad(part, &format!("repeats seed {s}")));
            }
            out.push(s);
        }
    }
    Ok(out)
}

/// `maddpg,maddpg-e` and so on; each must be one of [`ALL_ARMS`], none twice.
pub fn parse_algos(text: &str) -> Result<Vec<String>, Error> {
    let mut out: Vec<String> = Vec::new();
    for a in text.split(',').map(str::trim) {
        if arm(a).is_err() {
            return Err(Error::Input(format!(
                "--algos {text}: `{a}` is not one of {} ({CONTROL}: MADDPG with r_e counted twice)",
                ALL_ARMS.join(", ")
            )));
        }
        if out.iter().any(|x| x == a) {
            return Err(Error::Input(format!(
                "--algos {text}: `{a}` is named twice"
            )));
        }
        out.push(a.to_string());
    }
    Ok(out)
}

impl Request {
    /// The config of one run.
    pub fn run_config(&self, algo: &str, seed: u64) -> Result<Config, Error> {
        let mut c = self.config.clone();
        let (algorithm, gain) = arm(algo)?;
        c.train.algorithm = algorithm;
        c.reward.env_gain *= gain;
        c.task.start = Start::parse(&self.experiment)?;
        c.train.episodes = self.episodes;
        c.train.seed = seed;
        c.validate()?;
        Ok(c)
    }

    /// Every run's config, in [`Request::runs`] order.
    fn run_configs(&self) -> Result<Vec<Config>, Error> {
        self.runs()
            .iter()
            .map(|(a, s)| self.run_config(a, *s))
            .collect()
    }

    fn runs(&self) -> Vec<(String, u64)> {
        self.algos
            .iter()
            .flat_map(|a| self.seeds.iter().map(move |s| (a.clone(), *s)))
            .collect()
    }

    /// Writes `compare.json` and `config.json` into `out`; refuses a folder that holds another
    /// comparison.
    fn save(&self, out: &Path, existing: Existing) -> Result<(), Error> {
        let path = out.join("compare.json");
        if path.exists() && existing == Existing::Refuse {
            return Err(Error::Input(format!(
                "--out {} already holds a comparison; pass --resume {0} to continue it or --force to replace it",
                out.display()
            )));
        }
        std::fs::create_dir_all(out)
            .map_err(|e| Error::Input(format!("cannot create --out {}: {e}", out.display())))?;
        let json = serde_json::to_string_pretty(self).expect("a request serialises");
        run::write_atomic(out, "compare.json", (json + "\n").as_bytes())?;
        run::write_atomic(
            out,
            "config.json",
            (self.config.to_json() + "\n").as_bytes(),
        )
    }

    /// Reads `DIR/compare.json`.
    pub fn load(out: &Path) -> Result<Request, Error> {
        let path = out.join("compare.json");
        let text = std::fs::read_to_string(&path).map_err(|e| {
            Error::Input(format!(
                "cannot read {} ({e}): is {} a comparison folder?",
                path.display(),
                out.display()
            ))
        })?;
        serde_json::from_str(&text).map_err(|e| {
            Error::Input(format!(
                "{} is not a comparison request ({e})",
                path.display()
            ))
        })
    }
}

/// The preset's config with the request's experiment and episodes: what a request's config is
/// when no `--config`, `--criterion` or `--set` changed it.
pub(crate) fn request_base(r: &Request) -> Result<Config, Error> {
    let mut c = Config::preset(&r.preset)?;
    c.task.start = Start::parse(&r.experiment)?;
    c.train.episodes = r.episodes;
    Ok(c)
}

/// Runs the comparison in this process, `jobs` runs at a time, then gathers it.
pub fn run_local(req: &Request, out: &Path, jobs: usize, existing: Existing) -> Result<i32, Error> {
    let runs = req.runs();
    // Every run's config, made (and so validated) before anything is written or starts.
    let configs = req.run_configs()?;
    req.save(out, existing)?;
    let run_existing = if existing == Existing::Replace {
        Existing::Replace
    } else {
        Existing::Resume
    };
    run::catch_signals();
    let total = (runs.len() * req.episodes) as u64;
    let (multi, overall, per_run) = progress_bars(total);
    let terminal = !multi.is_hidden();
    let next = AtomicUsize::new(0);
    let done_eps: Vec<AtomicUsize> = runs.iter().map(|_| AtomicUsize::new(0)).collect();
    let tally = Tally::default();
    let finished = &tally.finished;
    let t0 = Instant::now();
    let last_line = Mutex::new(Instant::now());
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1).min(runs.len().max(1)) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                if k >= runs.len() || run::STOP.load(Ordering::SeqCst) {
                    break;
                }
                let (algo, seed) = &runs[k];
                let name = format!("{algo} seed {seed}");
                let bar = multi.add(ProgressBar::new(req.episodes as u64));
                bar.set_style(per_run.clone());
                bar.set_prefix(name.clone());
                let progress = |n: usize, success: f64| {
                    let before = done_eps[k].swap(n, Ordering::SeqCst);
                    bar.set_position(n as u64);
                    bar.set_message(format!("success {:.0} %", 100.0 * success));
                    if n >= before {
                        overall.inc((n - before) as u64);
                    }
                    if !terminal {
                        let mut last = last_line.lock().expect("progress lock");
                        if last.elapsed() > Duration::from_secs(30) {
                            *last = Instant::now();
                            let sum: usize =
                                done_eps.iter().map(|d| d.load(Ordering::SeqCst)).sum();
                            eprintln!(
                                "compare: {sum}/{total} episodes, {} of {} runs finished, {:.0} s",
                                finished.load(Ordering::SeqCst),
                                runs.len(),
                                t0.elapsed().as_secs_f64()
                            );
                        }
                    }
                };
                let dir = run::run_dir(out, algo, *seed);
                let outcome = run::train_in(configs[k].clone(), &dir, run_existing, &progress);
                tally.record(&name, outcome, &multi, terminal);
                bar.finish_and_clear();
                multi.remove(&bar);
            });
        }
    });
    overall.finish_and_clear();
    let interrupted = tally.interrupted.load(Ordering::SeqCst);
    let errors = tally.errors.into_inner().expect("error lock");
    for e in &errors {
        eprintln!("maddpg-e: {e}");
    }
    if run::STOP.load(Ordering::SeqCst) {
        eprintln!(
            "maddpg-e: comparison interrupted ({} runs stopped with a checkpoint); continue it with `maddpg-e compare --resume {}`",
            interrupted,
            out.display()
        );
        return Ok(130);
    }
    gather(out)?;
    Ok(if errors.is_empty() { 0 } else { 1 })
}

/// The overall bar, and the style of each run's bar.
fn progress_bars(total: u64) -> (MultiProgress, ProgressBar, ProgressStyle) {
    let multi = MultiProgress::new();
    let overall = multi.add(ProgressBar::new(total));
    overall.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} all runs [{bar:30}] {pos}/{len} episodes, ETA {eta} {msg}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let per_run = ProgressStyle::with_template("  {prefix:24} [{bar:30}] {pos}/{len} {msg}")
        .expect("a valid template")
        .progress_chars("=> ");
    (multi, overall, per_run)
}

/// How the runs of a comparison ended, counted across its worker threads.
#[derive(Default)]
struct Tally {
    errors: Mutex<Vec<String>>,
    interrupted: AtomicUsize,
    finished: AtomicUsize,
}

impl Tally {
    /// Counts one run's outcome and says it (above the bars on a terminal, else a log line).
    fn record(
        &self,
        name: &str,
        outcome: Result<Outcome, Error>,
        multi: &MultiProgress,
        terminal: bool,
    ) {
        match outcome {
            Ok(Outcome::Finished(s)) => {
                self.finished.fetch_add(1, Ordering::SeqCst);
                let line = format!(
                    "{name}: done, greedy success {:.3}, {} s",
                    s["greedy_success"].as_f64().unwrap_or(f64::NAN),
                    s["seconds"]
                );
                if terminal {
                    multi.println(line).ok();
                } else {
                    eprintln!("compare: {line}");
                }
            }
            Ok(Outcome::Interrupted(n)) => {
                self.interrupted.fetch_add(1, Ordering::SeqCst);
                let _ = multi.println(format!(
                    "{name}: interrupted at episode {n}, checkpoint written"
                ));
            }
            Err(e) => self
                .errors
                .lock()
                .expect("error lock")
                .push(format!("{name}: {e}")),
        }
    }
}

/// The `train` line of every run, for GNU parallel or a Slurm array; writes the request so that
/// `--gather` and `--resume` know it.
pub fn plan(req: &Request, out: &Path, existing: Existing) -> Result<Vec<String>, Error> {
    req.run_configs()?;
    req.save(out, existing)?;
    let exe = std::env::current_exe()?;
    let abs = std::fs::canonicalize(out)?;
    let q = |p: &Path| shell_quote(&p.display().to_string());
    Ok(req
        .runs()
        .into_iter()
        .map(|(a, s)| {
            // The control is MADDPG with reward.env_gain doubled.
            let (algo, gain) = match arm(&a) {
                Ok((alg, g)) if g != 1.0 => (
                    alg.name().to_string(),
                    format!(" --set reward.env_gain={}", g * req.config.reward.env_gain),
                ),
                _ => (a.clone(), String::new()),
            };
            format!(
                "{} train --preset {} --config {} --algo {algo}{gain} --experiment {} --episodes {} --seed {s} --resume --out {}",
                q(&exe),
                req.preset,
                q(&abs.join("config.json")),
                req.experiment,
                req.episodes,
                q(&run::run_dir(&abs, &a, s)),
            )
        })
        .collect())
}

fn shell_quote(s: &str) -> String {
    if s.chars()
        .all(|c| c.is_ascii_alphanumeric() || "/._-+=:".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

#[derive(Args)]
pub struct CompareArgs {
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
}

/// `maddpg-e compare`.
pub fn run(args: CompareArgs) -> Result<i32, Error> {
    let CompareArgs {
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
    } = args;
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(Error::Input(
            "--jobs = 0: at least one run must go at a time".into(),
        ));
    }
    if let Some(dir) = gather {
        crate::gather::gather(&dir)?;
        return Ok(0);
    }
    if let Some(dir) = resume {
        let req = Request::load(&dir)?;
        return run_local(&req, &dir, jobs, Existing::Resume);
    }
    let out = out.expect("clap requires --out here");
    Start::parse(&experiment)?;
    let cfg = config.resolve(&[format!("task.start={experiment}")])?;
    let req = Request {
        experiment,
        episodes: cfg.train.episodes,
        seeds: parse_seeds(&seeds)?,
        algos: parse_algos(&algos)?,
        preset: config.preset.clone(),
        config: cfg,
    };
    let existing = if force {
        Existing::Replace
    } else {
        Existing::Refuse
    };
    if plan {
        for line in self::plan(&req, &out, existing)? {
            println!("{line}");
        }
        return Ok(0);
    }
    run_local(&req, &out, jobs, existing)
}
