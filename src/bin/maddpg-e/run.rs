//! One training run in one folder, safe to interrupt and to resume.
//!
//! The folder holds `config.json` (the resolved config), `episodes.csv` (written as episodes
//! finish), `checkpoint.safetensors` (a snapshot every `train.checkpoint_every` episodes once
//! `train.checkpoint_seconds` have passed since the last, and on Ctrl-C or SIGTERM, written
//! atomically), and once the run is done `model.safetensors`,
//! `curve.csv` and `summary.json`. `summary.json` is written last: its presence marks a finished
//! run, and the snapshot is then removed (it can be as large as the replay buffer).
//!
//! A folder that holds a run is never overwritten unless asked (`--force`); `--resume`
//! continues from the snapshot, cutting `episodes.csv` back to the episodes the snapshot has
//! seen, so that the resumed run writes the same file byte for byte as an uninterrupted one.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use maddpg_e::config::Config;
use maddpg_e::experiments::curve::{parse_episodes, Curve};
use maddpg_e::experiments::summary::learners_windows;
use maddpg_e::metrics::{csv_header, METRIC_COLUMNS};
use maddpg_e::trainer::Trainer;
use maddpg_e::Error;

/// Set by Ctrl-C or SIGTERM: every run writes a snapshot at its next episode end and stops.
pub static STOP: AtomicBool = AtomicBool::new(false);

/// Installs the handler for [`STOP`] (once per process).
pub fn catch_signals() {
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst));
}

/// The files of a run folder.
pub const CONFIG: &str = "config.json";
pub const EPISODES: &str = "episodes.csv";
pub const SNAPSHOT: &str = "checkpoint.safetensors";
pub const MODEL: &str = "model.safetensors";
pub const CURVE: &str = "curve.csv";
pub const SUMMARY: &str = "summary.json";
const RUN_FILES: [&str; 6] = [CONFIG, EPISODES, SNAPSHOT, MODEL, CURVE, SUMMARY];

/// Greedy episodes in a run's final evaluation, and the offset of their seed from the run's.
pub const GREEDY_EPISODES: usize = 200;
pub const GREEDY_SEED_OFFSET: u64 = 1_000_000;

/// What to do with a folder that already holds a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Existing {
    Refuse,
    Replace,
    Resume,
}

/// How a run ended.
pub enum Outcome {
    /// The run's `summary.json` (also when it had finished before).
    Finished(serde_json::Value),
    /// Stopped by a signal after writing a snapshot at this many episodes.
    Interrupted(usize),
}

fn io(dir: &Path, what: &str, e: std::io::Error) -> Error {
    Error::Input(format!("cannot write {what} in {}: {e}", dir.display()))
}

/// Writes `bytes` to `dir/name` through a temporary file and a rename.
pub fn write_atomic(dir: &Path, name: &str, bytes: &[u8]) -> Result<(), Error> {
    let tmp = dir.join(format!("{name}.tmp"));
    std::fs::write(&tmp, bytes).map_err(|e| io(dir, name, e))?;
    std::fs::rename(&tmp, dir.join(name)).map_err(|e| io(dir, name, e))
}

/// The run files present in `dir`.
pub fn run_files(dir: &Path) -> Vec<&'static str> {
    RUN_FILES
        .iter()
        .copied()
        .filter(|f| dir.join(f).exists())
        .collect()
}

/// The first field where two configs differ, as `path: A there, B here`.
fn config_diff(there: &Config, here: &Config) -> Option<String> {
    fn walk(p: &str, a: &serde_json::Value, b: &serde_json::Value) -> Option<String> {
        match (a, b) {
            (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
                x.iter().find_map(|(k, v)| {
                    let q = if p.is_empty() {
                        k.clone()
                    } else {
                        format!("{p}.{k}")
                    };
                    walk(&q, v, y.get(k).unwrap_or(&serde_json::Value::Null))
                })
            }
            _ if a != b => Some(format!("{p}: {a} there, {b} here")),
            _ => None,
        }
    }
    walk(
        "",
        &serde_json::to_value(there).ok()?,
        &serde_json::to_value(here).ok()?,
    )
}

/// Reads a finished run's summary.
pub fn read_summary(dir: &Path) -> Result<serde_json::Value, Error> {
    let text = std::fs::read_to_string(dir.join(SUMMARY))
        .map_err(|e| Error::Input(format!("cannot read {}: {e}", dir.join(SUMMARY).display())))?;
    serde_json::from_str(&text)
        .map_err(|e| Error::Input(format!("{} is not JSON ({e})", dir.join(SUMMARY).display())))
}

/// Keeps the header and the first `episodes` rows of `episodes.csv` (a snapshot's), dropping
/// rows written after it and any half-written line.
fn cut_csv(path: &Path, episodes: usize) -> Result<(), Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Input(format!("cannot read {}: {e}", path.display())))?;
    if text.lines().next() != Some(csv_header().as_str()) {
        return Err(Error::Input(format!(
            "{} has other columns than this version writes (an earlier version's run): finish it with that version, or use --force to start it again",
            path.display()
        )));
    }
    let mut end = 0;
    for (k, line) in text.split_inclusive('\n').enumerate() {
        if k > episodes {
            break;
        }
        if !line.ends_with('\n') {
            break;
        }
        end += line.len();
        if k == episodes {
            std::fs::OpenOptions::new()
                .write(true)
                .open(path)?
                .set_len(end as u64)?;
            return Ok(());
        }
    }
    Err(Error::Input(format!(
        "{} holds fewer rows than its snapshot's {episodes} episodes: the run cannot be resumed (use --force to start it again)",
        path.display()
    )))
}

/// Progress of one run, called after every episode: the episodes done so far and the rolling
/// success, the fraction of the last (up to) [`ROLLING`] episodes that found the target.
pub type Progress<'a> = &'a (dyn Fn(usize, f64) + Sync);

/// The window of the progress bar's rolling success (the page's too).
pub const ROLLING: usize = 100;

/// Says once per process when a candle-engine run sums by the CPU: in the default build on an
/// AVX-512 CPU candle calls `gemm`'s AVX-512 kernels, whose narrow products do not give the
/// AVX2 kernels' bits (src/learn/matmul/avx2_order.rs covers the fast engine only).
fn note_candle_on_avx512(cfg: &Config) {
    static SAID: std::sync::Once = std::sync::Once::new();
    if cfg.train.engine == maddpg_e::config::Engine::Candle
        && maddpg_e::matmul::kernel_name() == "gemm-avx512"
    {
        SAID.call_once(|| {
            eprintln!(
                "maddpg-e: note: train.engine = candle on an AVX-512 CPU sums its products by \
                 this CPU (runs made without AVX-512 differ in the last bits); a build with \
                 `cargo build --release --no-default-features` gives the AVX2 sums"
            )
        });
    }
}

/// Trains `cfg` in `dir` to the end (or to a signal).
pub fn train_in(
    cfg: Config,
    dir: &Path,
    existing: Existing,
    progress: Progress,
) -> Result<Outcome, Error> {
    cfg.validate()?;
    if let Some(done) = check_existing(&cfg, dir, existing)? {
        return Ok(done);
    }
    std::fs::create_dir_all(dir).map_err(|e| io(dir, "the folder", e))?;
    note_candle_on_avx512(&cfg);
    let t0 = Instant::now();
    let (mut tr, resumed_from) = if existing == Existing::Resume && dir.join(SNAPSHOT).exists() {
        let bytes = std::fs::read(dir.join(SNAPSHOT))?;
        let tr = Trainer::restore(&bytes).map_err(|e| {
            Error::Input(format!(
                "{}: {e} (use --force to start the run again)",
                dir.join(SNAPSHOT).display()
            ))
        })?;
        cut_csv(&dir.join(EPISODES), tr.episodes_done())?;
        let n = tr.episodes_done();
        (tr, n)
    } else {
        write_atomic(dir, CONFIG, (cfg.to_json() + "\n").as_bytes())?;
        std::fs::write(dir.join(EPISODES), csv_header() + "\n")
            .map_err(|e| io(dir, EPISODES, e))?;
        (Trainer::new(cfg)?, 0)
    };
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(dir.join(EPISODES))
        .map_err(|e| io(dir, EPISODES, e))?;
    let mut csv = std::io::BufWriter::new(file);
    let (every, gap) = (
        tr.cfg.train.checkpoint_every,
        tr.cfg.train.checkpoint_seconds,
    );
    // The session's start counts as a snapshot: a resumed run has one that recent.
    let mut last_snapshot = Instant::now();
    let mut snaps = SnapshotStats::default();
    // The last snapshot's sync and rename, on its own thread while training goes on.
    let mut syncing: Option<Syncing> = None;
    // The rolling success counts this session's episodes (a resumed run's window starts afresh).
    let mut window = std::collections::VecDeque::with_capacity(ROLLING);
    let rate = |w: &std::collections::VecDeque<bool>| match w.len() {
        0 => 0.0,
        k => w.iter().filter(|&&x| x).count() as f64 / k as f64,
    };
    progress(tr.episodes_done(), rate(&window));
    while !tr.finished() {
        tr.run_episode()?;
        for r in tr.take_rows() {
            writeln!(csv, "{}", r.csv_line()).map_err(|e| io(dir, EPISODES, e))?;
            if window.len() == ROLLING {
                window.pop_front();
            }
            window.push_back(r.score > 0.0);
        }
        let n = tr.episodes_done();
        progress(n, rate(&window));
        let stop = STOP.load(Ordering::SeqCst);
        let due = n % every == 0 && last_snapshot.elapsed().as_secs_f64() >= gap;
        if (due || stop) && !tr.finished() {
            // The CSV reaches the snapshot's episode before the snapshot exists.
            csv.flush().map_err(|e| io(dir, EPISODES, e))?;
            // The last one must be in place before its `.tmp` is written again.
            wait_for(&mut syncing)?;
            let t = Instant::now();
            let written =
                maddpg_e::snapshot::write_unsynced(&tr.snapshot_parts()?, &dir.join(SNAPSHOT))?;
            snaps.record(t.elapsed().as_secs_f64(), &written.tmp);
            last_snapshot = Instant::now();
            if stop {
                written.commit()?;
            } else {
                syncing = Some(std::thread::spawn(move || written.commit()));
            }
        }
        if stop && !tr.finished() {
            return Ok(Outcome::Interrupted(n));
        }
    }
    csv.flush().map_err(|e| io(dir, EPISODES, e))?;
    drop(csv);
    wait_for(&mut syncing)?;
    finish(&tr, dir, resumed_from, t0.elapsed().as_secs_f64(), &snaps).map(Outcome::Finished)
}

/// What `existing` says to do with a run already in `dir`: refuse it, remove its files, or
/// check that it is a run of `cfg` (and return its summary if it has finished).
fn check_existing(cfg: &Config, dir: &Path, existing: Existing) -> Result<Option<Outcome>, Error> {
    let present = run_files(dir);
    if !present.is_empty() {
        match existing {
            Existing::Refuse => {
                return Err(Error::Input(format!(
                    "--out {} already holds a run ({}); pass --resume to continue it or --force to replace it",
                    dir.display(),
                    present.join(", ")
                )))
            }
            Existing::Replace => {
                for f in &present {
                    std::fs::remove_file(dir.join(f)).map_err(|e| io(dir, f, e))?;
                }
            }
            Existing::Resume => {
                if dir.join(CONFIG).exists() {
                    let text = std::fs::read_to_string(dir.join(CONFIG))?;
                    let there = Config::from_json(&text).map_err(|e| {
                        Error::Input(format!("{}: {e}", dir.join(CONFIG).display()))
                    })?;
                    if let Some(d) = config_diff(&there, cfg) {
                        return Err(Error::Input(format!(
                            "--out {} holds a run of another config ({d}); use another --out, or --force to replace it",
                            dir.display()
                        )));
                    }
                }
                if dir.join(SUMMARY).exists() {
                    return Ok(Some(Outcome::Finished(read_summary(dir)?)));
                }
            }
        }
    }
    Ok(None)
}

/// A snapshot's sync and rename running on its own thread.
type Syncing = std::thread::JoinHandle<maddpg_e::Result<()>>;

/// Waits until the snapshot being synced (if any) is in place.
fn wait_for(syncing: &mut Option<Syncing>) -> Result<(), Error> {
    match syncing.take() {
        Some(h) => h
            .join()
            .map_err(|_| Error::Checkpoint("the thread that syncs the snapshot panicked".into()))?,
        None => Ok(()),
    }
}

/// Snapshots written in this sitting: how many, the slowest write (on the training thread:
/// the sync and rename run beside it) and the largest file.
#[derive(Default)]
struct SnapshotStats {
    writes: usize,
    max_seconds: f64,
    max_bytes: u64,
}

impl SnapshotStats {
    fn record(&mut self, secs: f64, path: &Path) {
        self.writes += 1;
        self.max_seconds = self.max_seconds.max(secs);
        let bytes = std::fs::metadata(path).map_or(0, |m| m.len());
        self.max_bytes = self.max_bytes.max(bytes);
    }
}

/// The model, the curve, the greedy evaluation and the summary of a run that has finished.
fn finish(
    tr: &Trainer,
    dir: &Path,
    resumed_from: usize,
    secs: f64,
    snaps: &SnapshotStats,
) -> Result<serde_json::Value, Error> {
    write_atomic(dir, MODEL, &tr.save_checkpoint()?)?;
    let text = std::fs::read_to_string(dir.join(EPISODES))?;
    let rows =
        parse_episodes(&text).map_err(|e| Error::Input(format!("{}: {e}", dir.display())))?;
    write_atomic(dir, CURVE, Curve::from_rows(&rows).to_csv().as_bytes())?;
    let seed = tr.cfg.train.seed;
    let ev = tr.evaluate(GREEDY_EPISODES, seed + GREEDY_SEED_OFFSET, false)?;
    let score = maddpg_e::metrics::column("score").expect("a column");
    let success = |r: &[[f64; METRIC_COLUMNS.len()]]| {
        if r.is_empty() {
            f64::NAN
        } else {
            r.iter().filter(|x| x[score] > 0.0).count() as f64 / r.len() as f64
        }
    };
    let mean = |name: &str| {
        let k = maddpg_e::metrics::column(name).expect("a column");
        rows.iter().map(|r| r[k]).sum::<f64>() / rows.len().max(1) as f64
    };
    let learned: Vec<bool> = rows.iter().map(|r| r[score] > 0.0).collect();
    let windows = learners_windows(&learned, tr.cfg.train.demo_episodes);
    let team_share = match ev.successes {
        0 => serde_json::Value::Null,
        k => (ev.team_catches as f64 / k as f64).into(),
    };
    let summary = serde_json::json!({
        "out": dir.display().to_string(),
        "algorithm": tr.cfg.train.algorithm.name(),
        "experiment": tr.cfg.task.start.name(),
        "criterion": format!("{:?}", tr.cfg.task.criterion).to_lowercase(),
        "seed": seed,
        "episodes": rows.len(),
        "success_first_300": success(&rows[..rows.len().min(300)]),
        "success_last_500": success(&rows[rows.len().saturating_sub(500)..]),
        "mean_return_ext": mean("return_ext"),
        "mean_return_total": mean("return_total"),
        "mean_score": mean("score"),
        "mean_search_time": mean("search_time"),
        "greedy_success": ev.success_rate(),
        "greedy_mean_search_time": ev.mean_search_time,
        "greedy_episodes": GREEDY_EPISODES,
        "greedy_seed": seed + GREEDY_SEED_OFFSET,
        "greedy_team_share": team_share,
        "learners_window": windows.to_json(),
        "env_steps": tr.total_steps(),
        "update_rounds": tr.updates(),
        "resumed_from_episode": resumed_from,
        "checkpoint_writes": snaps.writes,
        "checkpoint_seconds_max": (snaps.max_seconds * 1000.0).round() / 1000.0,
        "checkpoint_bytes_max": snaps.max_bytes,
        "seconds": (secs * 10.0).round() / 10.0,
    });
    write_atomic(dir, SUMMARY, (summary.to_string() + "\n").as_bytes())?;
    let snap = dir.join(SNAPSHOT);
    if snap.exists() {
        std::fs::remove_file(&snap).map_err(|e| io(dir, SNAPSHOT, e))?;
    }
    Ok(summary)
}

/// `DIR/<algo>/seed<k>`.
pub fn run_dir(out: &Path, algorithm: &str, seed: u64) -> PathBuf {
    out.join(algorithm).join(format!("seed{seed}"))
}
