//! `results/` is internally consistent: gathering a copy of each committed comparison again
//! writes the same `summary.csv`, `runs.csv` and `reference.json` from its runs' `curve.csv`
//! files; every run's config is the one its folder and the comparison name; and the page ships
//! the reference that gather wrote, not one written by hand.
#![cfg(not(target_arch = "wasm32"))]

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

const BIN: &str = env!("CARGO_BIN_EXE_maddpg-e");

/// What `compare --gather` writes besides the figures.
const GATHERED: [&str; 7] = [
    "summary.csv",
    "runs.csv",
    "reference.json",
    "summary.md",
    "field.csv",
    "pairs.csv",
    "marl-eval.json",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn comparisons() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join("results"))
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect())
        .unwrap_or_default();
    out.retain(|p| p.join("compare.json").exists());
    out.sort();
    out
}

#[test]
fn every_comparison_in_results_regathers_to_the_same_files() {
    let all = comparisons();
    assert!(!all.is_empty(), "results/ holds no comparison");
    for dir in all {
        let req: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join("compare.json")).unwrap()).unwrap();
        let copy = std::env::temp_dir().join(format!(
            "maddpg-e-results-{}-{}",
            std::process::id(),
            dir.file_name().unwrap().to_string_lossy()
        ));
        let _ = std::fs::remove_dir_all(&copy);
        common::copy_tree(&dir, &copy);
        for f in GATHERED {
            std::fs::remove_file(copy.join(f)).unwrap();
        }
        let out = Command::new(BIN)
            .args(["compare", "--gather"])
            .arg(&copy)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        for f in GATHERED {
            assert_eq!(
                std::fs::read(copy.join(f)).unwrap(),
                std::fs::read(dir.join(f)).unwrap(),
                "{} in {}",
                f,
                dir.display()
            );
        }
        // Every run the request names is there, finished, with its own config.
        for algo in req["algos"].as_array().unwrap() {
            for seed in req["seeds"].as_array().unwrap() {
                let run = dir.join(algo.as_str().unwrap()).join(format!("seed{seed}"));
                let cfg: serde_json::Value =
                    serde_json::from_slice(&std::fs::read(run.join("config.json")).unwrap())
                        .unwrap();
                if algo != "maddpg-2re" {
                    assert_eq!(&cfg["train"]["algorithm"], algo, "{}", run.display());
                }
                assert_eq!(&cfg["train"]["seed"], seed, "{}", run.display());
                assert_eq!(cfg["task"]["start"], req["experiment"], "{}", run.display());
                assert_eq!(
                    cfg["train"]["episodes"],
                    req["episodes"],
                    "{}",
                    run.display()
                );
                let mut base = req["config"].clone();
                // The map's control arm is MADDPG with reward.env_gain doubled.
                if algo == "maddpg-2re" {
                    assert_eq!(cfg["train"]["algorithm"], "maddpg", "{}", run.display());
                    let gain = base["reward"]["env_gain"].as_f64().unwrap_or(1.0);
                    base["reward"]["env_gain"] = serde_json::json!(2.0 * gain);
                }
                base["train"]["algorithm"] = cfg["train"]["algorithm"].clone();
                base["train"]["seed"] = cfg["train"]["seed"].clone();
                // As configs, not as JSON: a run written before a field existed (the map's
                // evade-dense cells reuse results/page-E's runs, from before reward.env_gain)
                // reads with the field's default, which is what it ran with.
                let as_config = |v: &serde_json::Value| {
                    maddpg_e::config::Config::from_json(&v.to_string()).unwrap()
                };
                let used = as_config(&cfg);
                assert_eq!(
                    used,
                    as_config(&base),
                    "{}: the run's config is the comparison's",
                    run.display()
                );
                // The run reruns as it ran: `train --config RUN/config.json` reads the file
                // over its comparison's preset, so a field the file lacks (it predates the
                // field) must have the same value there as in the defaults the file was read
                // with above. (Before issue 29's interface fields were written into the
                // results/before29-* configs, such a rerun got the new preset's interface.)
                if let Some(preset) = req["preset"].as_str() {
                    let over_preset = maddpg_e::config::Config::preset(preset)
                        .unwrap()
                        .merge_json(&cfg.to_string())
                        .unwrap();
                    assert_eq!(
                        over_preset,
                        used,
                        "{}: read over the {preset} preset, the run's config changes",
                        run.display()
                    );
                }
                assert!(run.join("summary.json").exists() && run.join("curve.csv").exists());
            }
        }
        let _ = std::fs::remove_dir_all(&copy);
    }
}

#[test]
fn the_page_ships_the_reference_gather_wrote() {
    // The `browser` preset's curves, one file per experiment (results/page-E).
    for e in ["fixed1", "fixed2", "random"] {
        let shipped = std::fs::read(root().join(format!("www/public/reference/{e}.json"))).unwrap();
        let made = std::fs::read(root().join(format!("results/page-{e}/reference.json"))).unwrap();
        assert_eq!(
            shipped, made,
            "run `make reference` after regathering results/page-{e}"
        );
    }
    // The paper-scale panel: one shipped file per results/paper-E, and none without one.
    let mut paper = 0;
    for dir in comparisons() {
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        if !name.starts_with("paper-") {
            continue;
        }
        paper += 1;
        let shipped = std::fs::read(root().join(format!("www/public/reference/{name}.json")))
            .unwrap_or_else(|e| {
                panic!("www/public/reference/{name}.json: {e}; run `make reference`")
            });
        let made = std::fs::read(dir.join("reference.json")).unwrap();
        assert_eq!(
            shipped, made,
            "run `make reference` after regathering {name}"
        );
    }
    let shipped = std::fs::read_dir(root().join("www/public/reference"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with("paper-")
        })
        .count();
    assert_eq!(
        shipped, paper,
        "a shipped paper-scale reference has no comparison"
    );
}

#[test]
fn the_page_ships_the_map_that_the_cells_give() {
    let cells: Vec<PathBuf> = comparisons()
        .into_iter()
        .filter(|d| {
            let n = d.file_name().unwrap().to_string_lossy().into_owned();
            n.starts_with("map-") && !n.ends_with("-paper") && d.join("pairs.csv").exists()
        })
        .collect();
    let shipped = root().join("www/public/map");
    if cells.is_empty() {
        assert!(
            !shipped.join("index.json").exists(),
            "a shipped map has no cells"
        );
        return;
    }
    let out = std::env::temp_dir().join(format!("maddpg-e-map-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let made = Command::new(BIN)
        .arg("map")
        .args(&cells)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    let mut files: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut there: Vec<String> = std::fs::read_dir(&shipped)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    there.sort();
    assert_eq!(
        files, there,
        "run `make reference` after the map's cells change"
    );
    for f in &files {
        assert_eq!(
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(shipped.join(f)).unwrap(),
            "www/public/map/{f}: run `make reference`"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// Every run's config in `results/{prefix}-E`, the three starts.
fn report_configs(prefix: &str) -> Vec<(PathBuf, maddpg_e::config::Config)> {
    let mut out = Vec::new();
    for e in ["fixed1", "fixed2", "random"] {
        let dir = root().join(format!("results/{prefix}-{e}"));
        let algos = std::fs::read_dir(&dir).unwrap().filter_map(|d| d.ok());
        for algo in algos.filter(|d| d.path().is_dir()) {
            for run in std::fs::read_dir(algo.path())
                .unwrap()
                .filter_map(|d| d.ok())
            {
                let path = run.path().join("config.json");
                if path.exists() {
                    let text = std::fs::read_to_string(&path).unwrap();
                    let used = maddpg_e::config::Config::from_json(&text).unwrap();
                    out.push((path, used));
                }
            }
        }
    }
    out
}

/// The page's report (results/page-E, the reference curves) is the `browser` preset, no teacher,
/// reported on seeds 11-20: every committed run of it was made with that, field for field, but
/// for its own algorithm, start and seed. The report before issue 29 (results/page-teacher-E)
/// had the opt-in teacher on every run, and its reference says so.
#[test]
fn the_page_report_is_the_browser_preset_and_the_earlier_one_had_the_teacher() {
    use maddpg_e::config::Config;
    let preset = Config::preset("browser").unwrap();
    let runs = report_configs("page");
    for (path, used) in &runs {
        let mut want = preset.clone();
        want.train.algorithm = used.train.algorithm;
        want.train.seed = used.train.seed;
        want.task.start = used.task.start;
        assert_eq!(
            used,
            &want,
            "{} differs from the browser preset",
            path.display()
        );
    }
    assert_eq!(
        runs.len(),
        90,
        "three starts, three algorithms, seeds 11-20"
    );
    let taught = report_configs("page-teacher");
    assert_eq!(taught.len(), 90);
    for (path, used) in &taught {
        assert!(used.has_teacher(), "{} has no teacher", path.display());
    }
    for e in ["fixed1", "fixed2", "random"] {
        let dir = root().join(format!("results/page-teacher-{e}"));
        let text = std::fs::read_to_string(dir.join("reference.json")).unwrap();
        assert!(
            text.contains("teacher"),
            "{}: the reference does not name the teacher",
            dir.display()
        );
    }
}

/// The arms' names in the Makefile's `ABLATION_ARMS` order (`"NAME|preset|algos|sets"`).
fn ablation_arms() -> Vec<String> {
    let make = std::fs::read_to_string(root().join("Makefile")).unwrap();
    let start = make
        .find("ABLATION_ARMS := \\\n")
        .expect("the Makefile lists ABLATION_ARMS");
    let mut names = Vec::new();
    for line in make[start..].lines().skip(1) {
        let name = line
            .trim()
            .trim_start_matches('"')
            .split('|')
            .next()
            .unwrap();
        names.push(name.to_string());
        if !line.trim_end().ends_with('\\') {
            break;
        }
    }
    names
}

/// `maddpg-e ablations` on the arms `results/{prefix}ablation-NAME` that exist, run from the
/// repository's root so that the baseline's path prints as the docs write it.
fn ablation_table(prefix: &str) -> (usize, String) {
    let mut cmd = Command::new(BIN);
    cmd.current_dir(root()).args([
        "ablations",
        "--baseline",
        &format!("results/{prefix}paper-fixed1"),
    ]);
    let mut n = 0;
    for name in ablation_arms() {
        let d = format!("results/{prefix}ablation-{name}");
        if root().join(&d).join("runs.csv").exists() {
            cmd.arg(d);
            n += 1;
        }
    }
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (n, String::from_utf8(out.stdout).unwrap())
}

#[test]
fn the_ablation_tables_in_results_md_are_what_the_command_prints() {
    let doc = std::fs::read_to_string(root().join("docs/RESULTS.md")).unwrap();
    // Today's arms and those at an update every 100 steps: byte for byte.
    for prefix in ["", "u100-"] {
        let (n, table) = ablation_table(prefix);
        assert!(n >= 10, "{prefix}ablation-*: {n} arms");
        assert!(
            doc.contains(&table),
            "docs/RESULTS.md does not hold `make ablations-table ABLATION_PREFIX={prefix}`'s table:\n{table}"
        );
    }
    // Before issue 29: the numbers. Its change column was written by the script of the time
    // (`--preset touch` for what was then the browser preset; today's config reads those
    // requests with fields they predate), so each row is compared without it.
    let (n, table) = ablation_table("before29-");
    assert_eq!(n, 11);
    let without_change = |row: &str| {
        let mut cells: Vec<&str> = row.split(" | ").collect();
        cells.remove(1);
        cells.join(" | ")
    };
    let rows: Vec<String> = doc
        .lines()
        .filter(|l| l.starts_with("| "))
        .map(without_change)
        .collect();
    for line in table.lines().skip(2) {
        assert!(
            rows.contains(&without_change(line)),
            "docs/RESULTS.md's before-29 table lacks: {line}"
        );
    }
}
