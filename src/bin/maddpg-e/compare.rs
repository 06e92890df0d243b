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

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};

use maddpg_e::config::{Algorithm, Config, Start};
use maddpg_e::experiments::curve::{parse_episodes, Curve};
use maddpg_e::experiments::figures;
use maddpg_e::experiments::summary::{self, RunSummary, Series};
use maddpg_e::Error;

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

/// `maddpg,maddpg-e` and so on; each must be one of [`ALL_ALGOS`], none twice.
pub fn parse_algos(text: &str) -> Result<Vec<String>, Error> {
    let mut out: Vec<String> = Vec::new();
    for a in text.split(',').map(str::trim) {
        if Algorithm::parse(a).is_err() {
            return Err(Error::Input(format!(
                "--algos {text}: `{a}` is not one of {}",
                ALL_ALGOS.join(", ")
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
        c.train.algorithm = Algorithm::parse(algo)?;
        c.task.start = Start::parse(&self.experiment)?;
        c.train.episodes = self.episodes;
        c.train.seed = seed;
        c.validate()?;
        Ok(c)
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
fn request_base(r: &Request) -> Result<Config, Error> {
    let mut c = Config::preset(&r.preset)?;
    c.task.start = Start::parse(&r.experiment)?;
    c.train.episodes = r.episodes;
    Ok(c)
}

/// Runs the comparison in this process, `jobs` runs at a time, then gathers it.
pub fn run_local(req: &Request, out: &Path, jobs: usize, existing: Existing) -> Result<i32, Error> {
    req.save(out, existing)?;
    let runs = req.runs();
    let run_existing = if existing == Existing::Replace {
        Existing::Replace
    } else {
        Existing::Resume
    };
    // Every run's config, made (and so validated) before anything starts.
    let configs = runs
        .iter()
        .map(|(a, s)| req.run_config(a, *s))
        .collect::<Result<Vec<Config>, Error>>()?;
    run::catch_signals();
    let multi = MultiProgress::new();
    let total = (runs.len() * req.episodes) as u64;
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
    let terminal = !multi.is_hidden();
    let next = AtomicUsize::new(0);
    let done_eps: Vec<AtomicUsize> = runs.iter().map(|_| AtomicUsize::new(0)).collect();
    let errors: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let interrupted = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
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
                match run::train_in(configs[k].clone(), &dir, run_existing, &progress) {
                    Ok(Outcome::Finished(s)) => {
                        finished.fetch_add(1, Ordering::SeqCst);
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
                        interrupted.fetch_add(1, Ordering::SeqCst);
                        let _ = multi.println(format!(
                            "{name}: interrupted at episode {n}, checkpoint written"
                        ));
                    }
                    Err(e) => errors
                        .lock()
                        .expect("error lock")
                        .push(format!("{name}: {e}")),
                }
                bar.finish_and_clear();
                multi.remove(&bar);
            });
        }
    });
    overall.finish_and_clear();
    let errors = errors.into_inner().expect("error lock");
    for e in &errors {
        eprintln!("maddpg-e: {e}");
    }
    if run::STOP.load(Ordering::SeqCst) {
        eprintln!(
            "maddpg-e: comparison interrupted ({} runs stopped with a checkpoint); continue it with `maddpg-e compare --resume {}`",
            interrupted.load(Ordering::SeqCst),
            out.display()
        );
        return Ok(130);
    }
    gather(out)?;
    Ok(if errors.is_empty() { 0 } else { 1 })
}

/// The `train` line of every run, for GNU parallel or a Slurm array; writes the request so that
/// `--gather` and `--resume` know it.
pub fn plan(req: &Request, out: &Path, existing: Existing) -> Result<Vec<String>, Error> {
    req.save(out, existing)?;
    let exe = std::env::current_exe()?;
    let abs = std::fs::canonicalize(out)?;
    let q = |p: &Path| shell_quote(&p.display().to_string());
    Ok(req
        .runs()
        .into_iter()
        .map(|(a, s)| {
            format!(
                "{} train --preset {} --config {} --algo {a} --experiment {} --episodes {} --seed {s} --resume --out {}",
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

/// The run folders under `out` (`<algo>/seed<k>`), in the paper's algorithm order, seeds ascending.
fn run_folders(out: &Path) -> Vec<(String, u64, PathBuf)> {
    let mut found = Vec::new();
    for algo in ALL_ALGOS {
        let Ok(entries) = std::fs::read_dir(out.join(algo)) else {
            continue;
        };
        let mut seeds: Vec<(u64, PathBuf)> = entries
            .filter_map(|e| e.ok())
            .filter_map(|e| {
                let name = e.file_name().to_string_lossy().to_string();
                name.strip_prefix("seed")?
                    .parse::<u64>()
                    .ok()
                    .map(|s| (s, e.path()))
            })
            .collect();
        seeds.sort();
        found.extend(seeds.into_iter().map(|(s, p)| (algo.to_string(), s, p)));
    }
    found
}

/// A finished run's curve: `curve.csv`, or rebuilt from `episodes.csv` when it is missing.
fn load_curve(dir: &Path) -> Result<Curve, Error> {
    let at = |f: &str| dir.join(f);
    let read = |p: PathBuf| {
        std::fs::read_to_string(&p)
            .map_err(|e| Error::Input(format!("cannot read {}: {e}", p.display())))
    };
    if at(run::CURVE).exists() {
        Curve::parse(&read(at(run::CURVE))?)
            .map_err(|e| Error::Input(format!("{}: {e}", dir.display())))
    } else {
        let rows = parse_episodes(&read(at(run::EPISODES))?)
            .map_err(|e| Error::Input(format!("{}: {e}", dir.display())))?;
        Ok(Curve::from_rows(&rows))
    }
}

/// Summary and figures from whatever runs under `out` have finished.
pub fn gather(out: &Path) -> Result<(), Error> {
    let mut runs: Vec<RunSummary> = Vec::new();
    let mut curves: Vec<(String, Curve)> = Vec::new();
    let mut unfinished = Vec::new();
    for (algo, seed, dir) in run_folders(out) {
        if !dir.join(run::SUMMARY).exists() {
            unfinished.push(format!("{algo} seed {seed}"));
            continue;
        }
        let s = run::read_summary(&dir)?;
        let curve = load_curve(&dir)?;
        let greedy = s["greedy_success"].as_f64().unwrap_or(f64::NAN);
        runs.push(
            RunSummary::from_curve(&curve, greedy)
                .map_err(|e| Error::Input(format!("{}: {e}", dir.display())))?,
        );
        curves.push((algo, curve));
    }
    if runs.is_empty() {
        return Err(Error::Input(format!(
            "{} holds no finished run (looked for <algo>/seed<k>/summary.json)",
            out.display()
        )));
    }
    let experiments: Vec<&str> = runs.iter().map(|r| r.experiment.as_str()).collect();
    if experiments.iter().any(|e| *e != experiments[0]) {
        return Err(Error::Input(format!(
            "{} mixes experiments; gather one experiment per folder",
            out.display()
        )));
    }
    let algos = summary::summarise(&runs);
    // The command that made the runs, without its folder, so that a copy gathered elsewhere
    // writes the same files.
    let command = match Request::load(out) {
        Ok(r) => format!(
            "maddpg-e compare --experiment {} --episodes {} --seeds {} --algos {} --preset {}{}",
            r.experiment,
            r.episodes,
            r.seeds
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(","),
            r.algos.join(","),
            r.preset,
            if r.config == request_base(&r)? {
                String::new()
            } else {
                " --config DIR/config.json".into()
            },
        ),
        Err(_) => "maddpg-e compare --gather DIR".into(),
    };
    let summary_csv = summary::summary_csv(&algos);
    run::write_atomic(out, "summary.csv", summary_csv.as_bytes())?;
    run::write_atomic(out, "runs.csv", summary::runs_csv(&runs).as_bytes())?;
    run::write_atomic(
        out,
        "summary.md",
        summary::summary_md(&algos, &runs, &command).as_bytes(),
    )?;
    let series: Vec<Series> = ALL_ALGOS
        .iter()
        .filter(|a| curves.iter().any(|(x, _)| x == *a))
        .map(|a| Series {
            algorithm: a,
            curves: curves
                .iter()
                .filter(|(x, _)| x == a)
                .map(|(_, c)| c)
                .collect(),
        })
        .collect();
    let reference =
        maddpg_e::experiments::reference::reference_json(experiments[0], &command, &series);
    run::write_atomic(out, "reference.json", (reference + "\n").as_bytes())?;
    let figs = figures::write_all(out, &series, &algos, experiments[0]);
    eprintln!(
        "compare: {} finished runs summarised in {}/summary.md{}",
        runs.len(),
        out.display(),
        if unfinished.is_empty() {
            String::new()
        } else {
            format!("; not finished: {}", unfinished.join(", "))
        }
    );
    print!("{summary_csv}");
    // The summary is written first, so a figure that cannot be drawn loses nothing.
    figs.map(|_| ())
}
