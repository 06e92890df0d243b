//! `maddpg-e train` and `eval`: files, determinism byte for byte, one-line errors.
#![cfg(not(target_arch = "wasm32"))]

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_maddpg-e");
const QUICK: &str = r#"{"train": {"batch_size": 32, "learning_starts": 64, "update_every": 10}}"#;

fn train(out: &Path, seed: &str, cfg: &Path) -> std::process::Output {
    Command::new(BIN)
        .args([
            "train",
            "--algo",
            "maddpg-e",
            "--experiment",
            "random",
            "--episodes",
            "12",
        ])
        .args(["--seed", seed, "--preset", "touch", "--config"])
        .arg(cfg)
        .arg("--out")
        .arg(out)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap()
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("maddpg-e-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A fresh folder `name` holding `quick.json` (QUICK); returns both paths.
fn quick_folder(name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let base = tmp(name);
    std::fs::create_dir_all(&base).unwrap();
    let cfg = base.join("quick.json");
    std::fs::write(&cfg, QUICK).unwrap();
    (base, cfg)
}

/// `out`, once it is known to have succeeded (its stderr otherwise).
fn succeeded(out: std::process::Output) -> std::process::Output {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn same_seed_same_csv_byte_for_byte_and_eval_reads_the_model() {
    let (base, cfg) = quick_folder("det");
    let (a, b, c) = (base.join("a"), base.join("b"), base.join("c"));
    for (dir, seed) in [(&a, "7"), (&b, "7"), (&c, "8")] {
        succeeded(train(dir, seed, &cfg));
    }
    let csv = |d: &Path| std::fs::read(d.join("episodes.csv")).unwrap();
    assert_eq!(csv(&a), csv(&b));
    assert_ne!(csv(&a), csv(&c));
    let text = String::from_utf8(csv(&a)).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(header, maddpg_e::metrics::METRIC_COLUMNS.join(","));
    assert_eq!(text.lines().count(), 13);
    let cfg_json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("config.json")).unwrap()).unwrap();
    for k in ["phi", "delta", "omega", "k", "rho_min", "rho_max"] {
        assert!(
            cfg_json["emotion"][k].is_number(),
            "config.json lacks emotion.{k}"
        );
    }
    assert_eq!(cfg_json["train"]["seed"], 7);
    let out = Command::new(BIN)
        .args([
            "eval",
            "--experiment",
            "fixed1",
            "--episodes",
            "3",
            "--seed",
            "1",
            "--model",
        ])
        .arg(a.join("model.safetensors"))
        .output()
        .unwrap();
    let out = succeeded(out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rate = v["success_rate"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&rate));
    let _ = std::fs::remove_dir_all(&base);
}

fn one_line_error(args: &[&str], needle: &str) {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert!(!out.status.success(), "accepted {args:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
    assert!(err.contains(needle), "{err:?} lacks {needle:?}");
}

#[test]
fn bad_flags_configs_and_folders_are_one_line_errors() {
    let out = tmp("bad");
    let o = out.to_str().unwrap();
    one_line_error(
        &["train", "--algo", "dqn", "--out", o],
        "algorithm = dqn is not one of",
    );
    one_line_error(
        &["train", "--experiment", "fixed3", "--out", o],
        "experiment = fixed3",
    );
    one_line_error(&["train", "--episodes", "many", "--out", o], "--episodes");
    one_line_error(&["train", "--preset", "huge", "--out", o], "preset = huge");
    one_line_error(
        &["train", "--episodes", "0", "--out", o],
        "train.episodes = 0 is outside",
    );
    one_line_error(
        &["train", "--config", "/nonexistent.json", "--out", o],
        "cannot read --config",
    );
    std::fs::create_dir_all(&out).unwrap();
    let bad = out.join("bad.json");
    std::fs::write(&bad, r#"{"emotion": {"phi": 1.5}}"#).unwrap();
    one_line_error(
        &["train", "--config", bad.to_str().unwrap(), "--out", o],
        "emotion.phi = 1.5 is outside [0, 1]",
    );
    // A file where the folder should be.
    let file = out.join("a-file");
    std::fs::write(&file, "x").unwrap();
    one_line_error(
        &["train", "--episodes", "1", "--out", file.to_str().unwrap()],
        "cannot write",
    );
    one_line_error(
        &["eval", "--model", "/nonexistent.safetensors"],
        "cannot read --model",
    );
    std::fs::write(out.join("junk.safetensors"), "junk").unwrap();
    let junk = out.join("junk.safetensors");
    one_line_error(
        &["eval", "--model", junk.to_str().unwrap()],
        "bad checkpoint",
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_runs_config_json_reruns_it_without_repeating_its_flags() {
    // The seed, the algorithm and the start come from --config when their flags are left out
    // (they used to fall back to 1, maddpg-e and fixed1 over the file's).
    let (base, cfg) = quick_folder("rerun");
    let (a, b) = (base.join("a"), base.join("b"));
    succeeded(train(&a, "7", &cfg));
    succeeded(
        Command::new(BIN)
            .args(["train", "--config"])
            .arg(a.join("config.json"))
            .arg("--out")
            .arg(&b)
            .env("RAYON_NUM_THREADS", "1")
            .output()
            .unwrap(),
    );
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(read(&a, "config.json"), read(&b, "config.json"));
    assert_eq!(read(&a, "episodes.csv"), read(&b, "episodes.csv"));
    let text = String::from_utf8(read(&b, "episodes.csv")).unwrap();
    let row = text.lines().nth(1).unwrap();
    // episode, algorithm, experiment, seed
    assert!(row.starts_with("1,maddpg-e,random,7,"), "{row}");
    let _ = std::fs::remove_dir_all(&base);
}
