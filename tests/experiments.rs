//! Runs that survive interruption, and `compare`: resume after SIGKILL and Ctrl-C gives the
//! same CSV byte for byte; a folder holding a run is refused; the summary equals what the
//! per-run CSVs give when recomputed here; a finished comparison resumed repeats nothing;
//! `--gather` from `curve.csv` files alone gives the same summary; bad lists are one-line errors.
#![cfg(not(target_arch = "wasm32"))]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use maddpg_e::experiments::summary::convergence_episode;

mod common;

const BIN: &str = env!("CARGO_BIN_EXE_maddpg-e");
/// Small and quick: updates start at once, every 10 steps, on batches of 32.
const QUICK: [&str; 6] = [
    "--set",
    "train.batch_size=32",
    "--set",
    "train.learning_starts=64",
    "--set",
    "train.update_every=10",
];

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("maddpg-e-exp-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn cmd(args: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(args).env("RAYON_NUM_THREADS", "1");
    c
}

fn ok(out: Output) -> Output {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Runs a command that must be refused with a one-line error containing `want`; returns the
/// error text.
fn refused(args: &[&str], want: &str) -> (Output, String) {
    let r = cmd(args).output().unwrap();
    assert!(!r.status.success(), "{args:?} succeeded");
    let err = String::from_utf8_lossy(&r.stderr).into_owned();
    assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(want), "{args:?}: {err}");
    (r, err)
}

fn train_args(out: &Path, episodes: &str, every: &str) -> Vec<String> {
    let mut v: Vec<String> = [
        "train",
        "--preset",
        "touch",
        "--algo",
        "maddpg-e",
        "--experiment",
        "random",
        "--seed",
        "5",
        "--episodes",
        episodes,
        "--set",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.push(format!("train.checkpoint_every={every}"));
    // A snapshot at every `every` episodes, however soon after the last.
    v.push("--set".into());
    v.push("train.checkpoint_seconds=0".into());
    v.extend(QUICK.iter().map(|s| s.to_string()));
    v.push("--out".into());
    v.push(out.display().to_string());
    v
}

fn spawn(args: &[String]) -> Child {
    Command::new(BIN)
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits until `dir` holds a snapshot and `episodes.csv` has gone past it.
fn wait_for_snapshot(dir: &Path, child: &mut Child) {
    let t0 = Instant::now();
    loop {
        let rows = std::fs::read_to_string(dir.join("episodes.csv"))
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if dir.join("checkpoint.safetensors").exists() && rows > 12 {
            return;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it was interrupted"
        );
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no snapshot after 2 minutes"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn read(p: PathBuf) -> Vec<u8> {
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A snapshot comes at every `checkpoint_every` episodes only once `checkpoint_seconds` have
/// passed since the last (or the session's start): the same run writes 3 at a gap of 0 and
/// none at a gap of an hour, and the same curve either way.
#[test]
fn snapshots_wait_for_their_gap() {
    let base = tmp("gap");
    let mut runs = Vec::new();
    for (name, gap) in [("hour", "3600"), ("none", "0")] {
        let out = base.join(name);
        let mut args = train_args(&out, "20", "5");
        args.push("--set".into());
        args.push(format!("train.checkpoint_seconds={gap}"));
        let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        let o = ok(cmd(&args).output().unwrap());
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        runs.push((v["checkpoint_writes"].as_u64(), read(out.join("curve.csv"))));
    }
    assert_eq!(
        runs[0].0,
        Some(0),
        "an hour's gap: no snapshot in 20 episodes"
    );
    assert_eq!(runs[1].0, Some(3), "no gap: episodes 5, 10 and 15");
    assert_eq!(runs[0].1, runs[1].1, "the snapshots changed the run");
}

#[test]
fn killed_and_interrupted_runs_resume_to_the_same_csv() {
    let base = tmp("resume");
    let (whole, killed, stopped) = (
        base.join("whole"),
        base.join("killed"),
        base.join("stopped"),
    );
    ok(Command::new(BIN)
        .args(train_args(&whole, "400", "5"))
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap());

    // SIGKILL: nothing is written on the way out; the last snapshot is all there is.
    let mut child = spawn(&train_args(&killed, "400", "5"));
    wait_for_snapshot(&killed, &mut child);
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!killed.join("summary.json").exists());
    let mut resume = train_args(&killed, "400", "5");
    resume.push("--resume".into());
    ok(Command::new(BIN)
        .args(&resume)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap());
    assert_eq!(
        read(whole.join("episodes.csv")),
        read(killed.join("episodes.csv"))
    );
    assert_eq!(
        read(whole.join("curve.csv")),
        read(killed.join("curve.csv"))
    );
    assert!(
        !killed.join("checkpoint.safetensors").exists(),
        "a finished run drops its snapshot"
    );

    // SIGINT: a snapshot at the next episode end, exit 130, then the same resume.
    let child = spawn(&train_args(&stopped, "400", "1000"));
    let t0 = Instant::now();
    while std::fs::read_to_string(stopped.join("episodes.csv")).map_or(0, |t| t.lines().count())
        < 20
    {
        assert!(t0.elapsed() < Duration::from_secs(120));
        std::thread::sleep(Duration::from_millis(5));
    }
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("--resume"));
    assert!(stopped.join("checkpoint.safetensors").exists());
    let mut resume = train_args(&stopped, "400", "1000");
    resume.push("--resume".into());
    ok(Command::new(BIN)
        .args(&resume)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap());
    assert_eq!(
        read(whole.join("episodes.csv")),
        read(stopped.join("episodes.csv"))
    );
}

#[test]
fn a_folder_holding_a_run_is_refused_unless_forced() {
    let base = tmp("refuse");
    let dir = base.join("run");
    ok(Command::new(BIN)
        .args(train_args(&dir, "6", "1000"))
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap());
    let before = read(dir.join("episodes.csv"));
    let model = read(dir.join("model.safetensors"));
    let out = Command::new(BIN)
        .args(train_args(&dir, "3", "1000"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("already holds a run") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(read(dir.join("episodes.csv")), before, "nothing touched");
    assert_eq!(read(dir.join("model.safetensors")), model);

    // --resume of another config is refused too, naming the field.
    let mut other = train_args(&dir, "9", "1000");
    other.push("--resume".into());
    let out = Command::new(BIN).args(&other).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("train.episodes: 6 there, 9 here"));

    let mut forced = train_args(&dir, "3", "1000");
    forced.push("--force".into());
    ok(Command::new(BIN)
        .args(&forced)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap());
    assert_eq!(
        String::from_utf8(read(dir.join("episodes.csv")))
            .unwrap()
            .lines()
            .count(),
        4
    );
}

fn compare_args(out: &Path) -> Vec<String> {
    let mut v: Vec<String> = [
        "compare",
        "--preset",
        "touch",
        "--experiment",
        "fixed2",
        "--episodes",
        "230",
        "--seeds",
        "3,4",
        "--algos",
        "maddpg-e,maddpg",
        "--jobs",
        "2",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(QUICK.iter().map(|s| s.to_string()));
    v.push("--out".into());
    v.push(out.display().to_string());
    v
}

/// summary.csv as (experiment, algorithm) -> column -> value.
fn summary_table(text: &str) -> Vec<(String, Vec<(String, f64)>)> {
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            let key = format!("{}/{}", cells[0], cells[1]);
            let vals = head
                .iter()
                .zip(&cells)
                .skip(2)
                .map(|(h, c)| (h.to_string(), c.parse().unwrap()))
                .collect();
            (key, vals)
        })
        .collect()
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
    (m, v.sqrt())
}

#[test]
fn compare_summarises_what_the_runs_give_resumes_without_repeating_and_gathers_from_curves() {
    let base = tmp("compare");
    let dir = base.join("cmp");
    ok(Command::new(BIN)
        .args(compare_args(&dir))
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap());
    for f in [
        "summary.csv",
        "summary.md",
        "runs.csv",
        "reward.svg",
        "score.svg",
        "bars.svg",
        "emotion.svg",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    // One format: the figures are SVG only (results/ commits them).
    assert!(!dir.join("score.png").exists());
    let summary = String::from_utf8(read(dir.join("summary.csv"))).unwrap();
    let table = summary_table(&summary);
    assert_eq!(table.len(), 2);

    // Recompute from the full CSVs, independently of the crate's curve and summary code.
    for (algo, row) in [("maddpg-e", &table[0]), ("maddpg", &table[1])] {
        assert_eq!(row.0, format!("fixed2/{algo}"));
        let get = |k: &str| row.1.iter().find(|(h, _)| h == k).unwrap().1;
        let mut reward = Vec::new();
        let mut score = Vec::new();
        let mut last10 = Vec::new();
        let mut greedy = Vec::new();
        for seed in [3, 4] {
            let run = dir.join(algo).join(format!("seed{seed}"));
            let text = String::from_utf8(read(run.join("episodes.csv"))).unwrap();
            let rows: Vec<Vec<String>> = text
                .lines()
                .skip(1)
                .map(|l| l.split(',').map(String::from).collect())
                .collect();
            assert_eq!(rows.len(), 230);
            let col = |name: &str| maddpg_e::metrics::column(name).unwrap();
            let mean = |name: &str, rs: &[Vec<String>]| {
                rs.iter()
                    .map(|r| r[col(name)].parse::<f64>().unwrap())
                    .sum::<f64>()
                    / rs.len() as f64
            };
            reward.push(mean("return_total", &rows));
            score.push(mean("score", &rows));
            // 230 episodes make 3 blocks; the last 10 % in whole blocks is the last block of 30.
            last10.push(mean("score", &rows[200..]) / 5.0);
            let s: serde_json::Value =
                serde_json::from_slice(&read(run.join("summary.json"))).unwrap();
            greedy.push(s["greedy_success"].as_f64().unwrap());
            assert_eq!(s["seed"], seed);
            let cfg: serde_json::Value =
                serde_json::from_slice(&read(run.join("config.json"))).unwrap();
            assert_eq!(cfg["train"]["seed"], seed);
            assert_eq!(cfg["train"]["algorithm"], algo);
            assert_eq!(cfg["task"]["start"], "fixed2");
        }
        for (name, xs) in [
            ("avg_reward", &reward),
            ("avg_score", &score),
            ("success_last10", &last10),
            ("greedy_success", &greedy),
        ] {
            let (m, s) = mean_std(xs);
            assert!(
                (get(&format!("{name}_mean")) - m).abs() < 1e-9,
                "{algo} {name}: {} vs {m}",
                get(&format!("{name}_mean"))
            );
            assert!(
                (get(&format!("{name}_std")) - s).abs() < 1e-9,
                "{algo} {name} std"
            );
        }
        assert_eq!(get("seeds"), 2.0);
    }

    // A finished comparison resumed repeats nothing.
    let stamp = |p: PathBuf| std::fs::metadata(p).unwrap().modified().unwrap();
    let csv = dir.join("maddpg").join("seed4").join("episodes.csv");
    let before = stamp(csv.clone());
    let out = ok(cmd(&["compare", "--resume", dir.to_str().unwrap()])
        .output()
        .unwrap());
    assert_eq!(stamp(csv), before);
    assert_eq!(String::from_utf8(out.stdout).unwrap(), summary);

    // Only curve.csv left: the same summary.
    let bare = base.join("bare");
    for algo in ["maddpg-e", "maddpg"] {
        for seed in [3, 4] {
            let from = dir.join(algo).join(format!("seed{seed}"));
            let to = bare.join(algo).join(format!("seed{seed}"));
            std::fs::create_dir_all(&to).unwrap();
            for f in ["curve.csv", "summary.json", "config.json"] {
                std::fs::copy(from.join(f), to.join(f)).unwrap();
            }
        }
    }
    std::fs::copy(dir.join("compare.json"), bare.join("compare.json")).unwrap();
    ok(cmd(&["compare", "--gather", bare.to_str().unwrap()])
        .output()
        .unwrap());
    assert_eq!(read(bare.join("summary.csv")), summary.as_bytes());

    // A second comparison into the same folder is refused.
    let out = Command::new(BIN).args(compare_args(&dir)).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("already holds a comparison"));
}

#[test]
fn bad_seeds_algos_and_sets_are_one_line_errors_naming_the_value() {
    let base = tmp("bad");
    let out = base.join("x");
    let o = out.to_str().unwrap();
    for (args, want) in [
        (
            vec!["compare", "--seeds", "1-x", "--out", o],
            "`1-x` is not a seed",
        ),
        (
            vec!["compare", "--seeds", "5-1", "--out", o],
            "`5-1` runs backwards",
        ),
        (
            vec!["compare", "--seeds", "1,2,1", "--out", o],
            "repeats seed 1",
        ),
        (
            vec!["compare", "--algos", "maddpg,dqn", "--out", o],
            "`dqn` is not one of maddpg-e, maddpg-icm, maddpg, maddpg-2re",
        ),
        (
            vec!["compare", "--set", "task.criterion=hug", "--out", o],
            "task.criterion",
        ),
        (
            vec!["compare", "--set", "emotion.k=2", "--out", o],
            "emotion.k = 2 is outside [0, 1]",
        ),
        (
            // The control doubles the gain: 6 is refused before anything runs.
            vec![
                "compare",
                "--algos",
                "maddpg-2re",
                "--set",
                "reward.env_gain=6",
                "--out",
                o,
            ],
            "reward.env_gain = 12 is outside [0, 10]",
        ),
        (
            vec!["train", "--set", "train.batch_sise=3", "--out", o],
            "train.batch_sise: unknown field",
        ),
        (
            vec!["train", "--set", "emotion.k", "--out", o],
            "expected key.path=value",
        ),
        (
            vec!["train", "--set", "emotion.k=abc", "--out", o],
            "emotion.k: invalid type: string \"abc\"",
        ),
        (vec!["compare", "--jobs", "0", "--out", o], "--jobs = 0"),
        (vec!["compare", "--resume", o], "a comparison folder?"),
        (
            vec!["compare", "--gather", base.to_str().unwrap()],
            "holds no finished run",
        ),
    ] {
        let (_, err) = refused(&args, want);
        assert!(!err.contains("line 1 column"), "{args:?}: {err}");
    }
    assert!(!out.exists(), "a refused command creates nothing");
}

/// The map's control arm: its runs are MADDPG with `reward.env_gain` doubled, listed under
/// their own name in every table, planned as `train --algo maddpg --set reward.env_gain=2`;
/// MADDPG-E's runs get `emotion-blocks.csv` and a summary section.
#[test]
fn the_control_arm_runs_as_maddpg_with_r_e_twice_under_its_own_name() {
    let base = tmp("control");
    let dir = base.join("cmp");
    let mut args = compare_args(&dir);
    let at = args.iter().position(|a| a == "maddpg-e,maddpg").unwrap();
    args[at] = "maddpg-e,maddpg-2re".into();
    let seeds = args.iter().position(|a| a == "3,4").unwrap();
    args[seeds] = "3".into();
    let mut plan = args.clone();
    plan.push("--plan".into());
    let lines = String::from_utf8(
        ok(Command::new(BIN)
            .args(&plan)
            .env("RAYON_NUM_THREADS", "1")
            .output()
            .unwrap())
        .stdout,
    )
    .unwrap();
    assert!(
        lines
            .lines()
            .any(|l| l.contains("--algo maddpg --set reward.env_gain=2 ")
                && l.contains("maddpg-2re/seed3")),
        "{lines}"
    );
    args.push("--force".into());
    ok(Command::new(BIN)
        .args(&args)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap());
    let cfg = std::fs::read_to_string(dir.join("maddpg-2re/seed3/config.json")).unwrap();
    let cfg = maddpg_e::config::Config::from_json(&cfg).unwrap();
    assert_eq!(cfg.train.algorithm, maddpg_e::config::Algorithm::Maddpg);
    assert_eq!(cfg.reward.env_gain, 2.0);
    let runs = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    assert!(
        runs.lines().any(|l| l.starts_with("fixed2,maddpg-2re,3,")),
        "{runs}"
    );
    let pairs = std::fs::read_to_string(dir.join("pairs.csv")).unwrap();
    assert!(pairs.contains("maddpg-e,maddpg-2re"), "{pairs}");
    let blocks = std::fs::read_to_string(dir.join("emotion-blocks.csv")).unwrap();
    assert!(
        blocks.lines().nth(1).unwrap().starts_with("maddpg-e,3,0,"),
        "{blocks}"
    );
    let md = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    assert!(md.contains("## What the emotion module did"));
    // Without the per-episode CSVs (a clone), gathering again keeps the blocks it had.
    let with_episodes = base.join("seed3-with-episodes");
    common::copy_tree(&dir.join("maddpg-e/seed3"), &with_episodes);
    std::fs::remove_file(dir.join("maddpg-e/seed3/episodes.csv")).unwrap();
    ok(cmd(&["compare", "--gather", dir.to_str().unwrap()])
        .output()
        .unwrap());
    assert_eq!(
        std::fs::read_to_string(dir.join("emotion-blocks.csv")).unwrap(),
        blocks
    );
    assert!(std::fs::read_to_string(dir.join("summary.md"))
        .unwrap()
        .contains("What the emotion module did"));
    // A seed added to such a clone (its run with `episodes.csv`): its blocks are computed, the
    // earlier seed's kept from the file. (The added run is seed 3's copy, so its rows are seed 3's.)
    common::copy_tree(&with_episodes, &dir.join("maddpg-e/seed4"));
    ok(cmd(&["compare", "--gather", dir.to_str().unwrap()])
        .output()
        .unwrap());
    let merged = std::fs::read_to_string(dir.join("emotion-blocks.csv")).unwrap();
    let seed4: String = blocks
        .lines()
        .skip(1)
        .map(|l| l.replacen("maddpg-e,3,", "maddpg-e,4,", 1) + "\n")
        .collect();
    assert_eq!(merged, blocks.clone() + &seed4);
    std::fs::remove_dir_all(dir.join("maddpg-e/seed4")).unwrap();
    std::fs::write(dir.join("emotion-blocks.csv"), &blocks).unwrap();
    ok(cmd(&["compare", "--gather", dir.to_str().unwrap()])
        .output()
        .unwrap());
    // `maddpg-e map` reads a cell by its folder's name: the index, the table, the curves.
    let cell = base.join("map-evade-sparse-fixed1");
    std::fs::rename(&dir, &cell).unwrap();
    let out = base.join("site");
    let (c_arg, o_arg) = (cell.to_str().unwrap(), out.to_str().unwrap());
    ok(cmd(&["map", c_arg, "--out", o_arg]).output().unwrap());
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("index.json")).unwrap()).unwrap();
    let c = &index["cells"][0];
    assert_eq!(c["cell"], "evade-sparse-fixed1");
    assert_eq!(
        (&c["target"], &c["reward"]),
        (&"evade".into(), &"sparse".into())
    );
    let p: Vec<f64> = c["p_e_over"]["maddpg-2re"]["avg_score"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(p[1] <= p[0] && p[0] <= p[2], "{p:?}");
    assert_eq!(c["emotion"]["runs"], 1);
    assert_eq!(
        std::fs::read(out.join("evade-sparse-fixed1.json")).unwrap(),
        std::fs::read(cell.join("reference.json")).unwrap()
    );
    let md = std::fs::read_to_string(out.join("map.md")).unwrap();
    assert!(md.contains("| evade-sparse-fixed1 | 1 |"), "{md}");
    refused(
        &["map", base.to_str().unwrap(), "--out", o_arg],
        "is not a map cell",
    );
}

#[test]
fn convergence_episode_on_constructed_series() {
    // Converged from the first block on: constant.
    assert_eq!(
        convergence_episode(&[(100, 2.0), (200, 2.0), (300, 2.0)]),
        Some(100)
    );
    // Within 10 % of the final 4.0 (that is, within 0.4) from the block ending at 300 on.
    assert_eq!(
        convergence_episode(&[(100, 0.0), (200, 3.5), (300, 3.7), (400, 3.61), (500, 4.0)]),
        Some(300)
    );
    // 4.5 leaves the band just before the end.
    assert_eq!(
        convergence_episode(&[(100, 0.0), (200, 3.5), (300, 3.61), (400, 4.5), (500, 4.0)]),
        Some(500)
    );
    // A dip back out of the band resets it.
    assert_eq!(
        convergence_episode(&[(100, 4.0), (200, 1.0), (300, 4.0), (400, 4.0)]),
        Some(300)
    );
    // A run that never succeeds has converged at 0 from its last success on.
    assert_eq!(
        convergence_episode(&[(100, 0.5), (200, 0.0), (300, 0.0)]),
        Some(200)
    );
    assert_eq!(convergence_episode(&[]), None);
}

#[test]
fn eval_plays_a_scripted_team_and_refuses_bad_policies_in_one_line() {
    let out = ok(cmd(&[
        "eval",
        "--policy",
        "encircle",
        "--experiment",
        "random",
        "--episodes",
        "5",
        "--criterion",
        "touch",
    ])
    .output()
    .unwrap());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["policy"], "encircle");
    assert_eq!(v["criterion"], "touch");
    assert!((0.0..=1.0).contains(&v["success_rate"].as_f64().unwrap()));
    for (args, want) in [
        (
            vec!["eval", "--policy", "swarm"],
            "--policy = swarm is not one of still, greedy, encircle, nearest, gather",
        ),
        (vec!["eval", "--experiment", "fixed1"], "--model"),
    ] {
        refused(&args, want);
    }
}

#[test]
fn bench_writes_every_key_as_json() {
    let base = tmp("bench");
    let file = base.join("native.json");
    let out = ok(cmd(&[
        "bench",
        "--json",
        "--scale",
        "0.002",
        "--out",
        file.to_str().unwrap(),
    ])
    .output()
    .unwrap());
    let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let written: serde_json::Value = serde_json::from_slice(&read(file)).unwrap();
    assert_eq!(printed, written);
    assert_eq!(printed["target"], "native");
    for k in maddpg_e::experiments::bench::KEYS {
        assert!(printed.get(k).is_some(), "{k} missing");
    }
    for b in ["1024", "256"] {
        assert!(
            printed["update_rounds_per_s"][b].as_f64().unwrap() > 0.0,
            "batch {b}"
        );
    }
    for k in [
        "env_steps_per_s",
        "act_us",
        "episode_ms",
        "icm_bonus_us",
        "icm_bonus_candle_us",
    ] {
        assert!(printed[k].as_f64().unwrap() > 0.0, "{k}");
    }
    // The roofline: the round's GFLOP/s is its FLOPs times its rate; the peak is measured.
    let flops = maddpg_e::experiments::roofline::update_round_flops(
        maddpg_e::world::Team::default(),
        64,
        1024,
    );
    let rate = printed["update_rounds_per_s"]["1024"].as_f64().unwrap();
    let gflops = printed["update_gflops"].as_f64().unwrap();
    assert!((gflops - flops * rate / 1e9).abs() < 1e-9 * gflops.max(1.0));
    assert!(printed["peak_gflops"].as_f64().unwrap() > 0.0);
    let r = cmd(&["bench", "--scale", "0"]).output().unwrap();
    assert!(String::from_utf8_lossy(&r.stderr).contains("--scale = 0 is outside (0, 100]"));
}

/// The update round's FLOPs by hand, matmul by matmul as `src/learn/maddpg/fast.rs` does them,
/// for three chasers (actor 18-64-64-2, critic 60-64-64-1): per chaser and batch row,
/// multiply-adds.
#[test]
fn the_update_rounds_flops_by_hand() {
    // The forward passes: 5,376 and 8,000.
    let actor_fwd = 18 * 64 + 64 * 64 + 64 * 2;
    let critic_fwd = 60 * 64 + 64 * 64 + 64;
    // The critic's backward for its weights, dW of all three layers and dA of the upper two:
    // 12,160.
    let critic_bwd_w = critic_fwd + (64 + 64 * 64);
    // The critic's backward for its input only, dA of the upper two layers and of the input
    // layer the actor's own two action columns: 4,288.
    let critic_bwd_in = 64 + 64 * 64 + 64 * 2;
    // The actor's backward for its weights, dW of all three and dA of the upper two: 9,600.
    let actor_bwd_w = actor_fwd + (64 * 2 + 64 * 64);
    let critic_step = actor_fwd /* target actor */ + critic_fwd /* target critic */
        + critic_fwd + critic_bwd_w;
    let actor_step = actor_fwd + critic_fwd + critic_bwd_in + actor_bwd_w;
    assert_eq!(critic_step + actor_step, 60_800);
    for batch in [256usize, 1024] {
        let by_hand = 2.0 * ((critic_step + actor_step) * 3 * batch) as f64;
        let f = maddpg_e::experiments::roofline::update_round_flops(
            maddpg_e::world::Team::default(),
            64,
            batch,
        );
        assert_eq!(f, by_hand, "batch {batch}");
    }
}

#[test]
fn bench_runs_one_part_alone_on_either_engine() {
    for engine in ["fast", "candle"] {
        let out = ok(cmd(&[
            "bench", "--only", "update", "--batch", "16", "--rounds", "2", "--engine", engine,
        ])
        .output()
        .unwrap());
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["engine"], engine);
        assert!(v["rounds_per_second"].as_f64().unwrap() > 0.0);
    }
    let out = ok(cmd(&["bench", "--only", "env", "--steps", "1000"])
        .output()
        .unwrap());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["steps"], 1000);
    for (args, says) in [
        (
            &["bench", "--only", "nope"][..],
            "--only = nope is not one of update, env",
        ),
        (
            &["bench", "--only", "update", "--engine", "turbo"][..],
            "train.engine: unknown variant `turbo`, expected `fast` or `candle`",
        ),
        (
            &["bench", "--only", "update", "--batch", "0"][..],
            "--batch = 0, --rounds = 200: both must be at least 1",
        ),
    ] {
        let (r, _) = refused(args, says);
        assert_eq!(r.status.code(), Some(1), "{args:?}");
    }
}

#[test]
fn eval_draws_the_first_episodes_paths() {
    let dir = tmp("trajectory");
    let base = dir.join("encircle");
    let out = ok(cmd(&[
        "eval",
        "--policy",
        "encircle",
        "--experiment",
        "fixed1",
        "--episodes",
        "1",
        "--figure",
        base.to_str().unwrap(),
    ])
    .output()
    .unwrap());
    let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let svg = std::fs::read_to_string(base.with_extension("svg")).unwrap();
    // The caption says what the evaluation counted: the one episode caught or not.
    let caught = printed["success_rate"].as_f64().unwrap() == 1.0;
    let want = if caught {
        "target searched at step"
    } else {
        "not searched in 50 steps"
    };
    assert!(svg.contains(want), "{want} not in the figure");
    assert!(svg.contains("encircle team, fixed1") && svg.contains("chaser 3"));
    assert!(svg.starts_with("<svg") && !base.with_extension("png").exists());
    // The steps as a table: a row per frame, the distances those of the positions beside them.
    let csv = std::fs::read_to_string(base.with_extension("csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(head.len(), 4 + 4 * 4 + 3);
    let col = |name: &str| head.iter().position(|&h| h == name).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() >= 2 && rows[0][col("step")] == 0.0);
    for r in &rows {
        let d = (r[col("chaser2_x")] - r[col("target_x")])
            .hypot(r[col("chaser2_y")] - r[col("target_y")]);
        assert!(
            (d - r[col("dist_2")]).abs() < 2e-5,
            "{d} against {}",
            r[col("dist_2")]
        );
    }
    let last = rows.last().unwrap();
    assert_eq!(last[col("terminated")] == 1.0, caught);
}

#[test]
fn the_teacher_is_an_opt_in_flag_that_config_json_shows() {
    // `--teacher` puts the scripted teacher over the preset; without it the preset has none.
    let base = tmp("teacher");
    let plan = |dir: &Path, teacher: bool| {
        let mut args = vec!["compare", "--plan", "--preset", "browser", "--seeds", "1"];
        args.extend(["--algos", "maddpg", "--out", dir.to_str().unwrap()]);
        if teacher {
            args.push("--teacher");
        }
        ok(cmd(&args).output().unwrap());
        let text = std::fs::read_to_string(dir.join("config.json")).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap()["train"].clone()
    };
    let plain = plan(&base.join("plain"), false);
    let taught = plan(&base.join("taught"), true);
    assert_eq!(
        (&plain["demo_episodes"], &plain["dagger"]),
        (&0.into(), &0.0.into())
    );
    assert_eq!(&taught["demo_episodes"], 500);
    assert_eq!(&taught["dagger"], 100.0);
    assert_eq!(&taught["demo_policy"], "wait");
    let _ = std::fs::remove_dir_all(&base);
}
