//! `compare --gather DIR`: the summary, the per-run table, the reference curves and the figures
//! from whatever runs under DIR have finished (from `curve.csv`, or `episodes.csv` without it).

use std::path::{Path, PathBuf};

use maddpg_e::experiments::curve::{parse_episodes, Curve};
use maddpg_e::experiments::emotion_blocks::RunBlocks;
use maddpg_e::experiments::summary::{self, RunSummary, Series};
use maddpg_e::experiments::{emotion_blocks, field, figures};
use maddpg_e::Error;

use crate::compare::{request_base, Request, ALL_ALGOS, ALL_ARMS};
use crate::run;

/// The run folders under `out` (`<algo>/seed<k>`), in the paper's algorithm order then the
/// control, seeds ascending.
fn run_folders(out: &Path) -> Vec<(String, u64, PathBuf)> {
    let mut found = Vec::new();
    for algo in ALL_ARMS {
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
        let mut summary = RunSummary::from_curve(&curve, greedy)
            .map_err(|e| Error::Input(format!("{}: {e}", dir.display())))?
            .with_run(&s);
        // The arm's name: the control's curve says `maddpg`, its folder `maddpg-2re`.
        summary.algorithm = algo.clone();
        runs.push(summary);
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
            match request_base(&r)? {
                base if r.config == base => String::new(),
                // The opt-in teacher over the preset, and nothing else.
                // (A run too short for the teacher's 500 demonstrations cannot be that.)
                base if base.with_teacher().is_ok_and(|t| t == r.config) => " --teacher".into(),
                // Another config; `--teacher` over it changes nothing, and says it was taught.
                _ if r.config.has_teacher() => " --config DIR/config.json --teacher".into(),
                _ => " --config DIR/config.json".into(),
            },
        ),
        // Runs gathered without a request (a folder of runs made elsewhere); a request that is
        // there but does not read is an error, not another command line in the summary.
        Err(_) if !out.join("compare.json").exists() => "maddpg-e compare --gather DIR".into(),
        Err(e) => return Err(e),
    };
    let summary_csv = summary::summary_csv(&algos);
    run::write_atomic(out, "summary.csv", summary_csv.as_bytes())?;
    run::write_atomic(out, "runs.csv", summary::runs_csv(&runs).as_bytes())?;
    // The field's statistics (IQM, intervals, P(X > Y)): their own tables and a section of the
    // summary.
    let fields = field::algo_fields(&runs);
    let pairs = field::pairs(&runs);
    run::write_atomic(out, "field.csv", field::field_csv(&fields).as_bytes())?;
    run::write_atomic(out, "pairs.csv", field::pairs_csv(&pairs).as_bytes())?;
    let marl = serde_json::to_string_pretty(&field::marl_eval_json(&runs)).expect("JSON");
    run::write_atomic(out, "marl-eval.json", (marl + "\n").as_bytes())?;
    let blocks = emotion_blocks(out)?;
    let md = summary::summary_md(&algos, &runs, &command)
        + &field::field_md(&fields, &pairs)
        + &blocks
            .as_ref()
            .map_or(String::new(), |b| emotion_blocks::blocks_md(b));
    run::write_atomic(out, "summary.md", md.as_bytes())?;
    let series: Vec<Series> = ALL_ARMS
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
    // The page's reference curves are the three algorithms' (the control is the map's alone).
    let algorithms: Vec<Series> = series
        .iter()
        .filter(|s| ALL_ALGOS.contains(&s.algorithm))
        .cloned()
        .collect();
    let reference =
        maddpg_e::experiments::reference::reference_json(experiments[0], &command, &algorithms);
    run::write_atomic(out, "reference.json", (reference + "\n").as_bytes())?;
    let figs = figures::write_all(out, &series, &algos, experiments[0]).and_then(|f| {
        match &blocks {
            Some(b) if !b.is_empty() => {
                figures::emotion_blocks(out, b, &format!("MADDPG-E, {}", experiments[0]))?;
            }
            _ => {}
        }
        Ok(f)
    });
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

/// What the emotion module did in each finished MADDPG-E run (`emotion-blocks.csv`): computed
/// from a run's `episodes.csv` where it has one, else that seed's rows of the file an earlier
/// gather wrote (a clone holds no per-episode CSVs; seeds added to a committed comparison have
/// them: nothing computed is lost). With no run to compute, or a run found in neither, the
/// earlier file is read as it is.
fn emotion_blocks(out: &Path) -> Result<Option<RunBlocks>, Error> {
    let file = out.join("emotion-blocks.csv");
    let runs: Vec<(u64, PathBuf)> = run_folders(out)
        .into_iter()
        .filter(|(a, _, d)| a == "maddpg-e" && d.join(run::SUMMARY).exists())
        .map(|(_, s, d)| (s, d))
        .collect();
    if runs.is_empty() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&file).ok();
    // (A file that does not parse gives no rows here; the fallback below names its error.)
    let earlier: RunBlocks = text
        .as_deref()
        .and_then(|t| emotion_blocks::parse_blocks_csv(t).ok())
        .unwrap_or_default();
    let known = |seed: u64| earlier.iter().find(|(_, s, _)| *s == seed);
    let computable = runs.iter().any(|(_, d)| d.join(run::EPISODES).exists());
    let complete = runs
        .iter()
        .all(|(s, d)| d.join(run::EPISODES).exists() || known(*s).is_some());
    if computable && complete {
        let mut all = Vec::new();
        for (seed, dir) in runs {
            let p = dir.join(run::EPISODES);
            if !p.exists() {
                all.push(known(seed).expect("checked above").clone());
                continue;
            }
            let text = std::fs::read_to_string(&p)
                .map_err(|e| Error::Input(format!("cannot read {}: {e}", p.display())))?;
            let (c, e) = emotion_blocks::c_and_e(&text)
                .map_err(|e| Error::Input(format!("{}: {e}", p.display())))?;
            all.push(("maddpg-e".to_string(), seed, emotion_blocks::blocks(&c, &e)));
        }
        let csv = emotion_blocks::blocks_csv(&all);
        run::write_atomic(out, "emotion-blocks.csv", csv.as_bytes())?;
        // The summary reads the file's rounded numbers, as a gather without the runs' episodes
        // does, so that both write the same summary.md.
        return emotion_blocks::parse_blocks_csv(&csv).map(Some);
    }
    match text {
        Some(text) => emotion_blocks::parse_blocks_csv(&text)
            .map(Some)
            .map_err(|e| Error::Input(format!("{}: {e}", file.display()))),
        None => Ok(None),
    }
}
