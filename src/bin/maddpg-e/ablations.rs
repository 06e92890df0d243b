//! `maddpg-e ablations --baseline DIR ARM...`: docs/RESULTS.md's ablation table (see
//! `maddpg_e::experiments::ablation`) from the gathered comparisons' `runs.csv` and
//! `compare.json` alone. An arm's name is its folder's after `ablation-`; its change is the
//! config fields in which its request differs from the baseline's (from its own preset's, when
//! it names another preset).

use std::path::{Path, PathBuf};

use clap::Args;

use maddpg_e::experiments::ablation::{self, Arm, ArmRun};
use maddpg_e::Error;

use crate::compare::{request_base, Request};
use crate::run;

#[derive(Args)]
pub struct AblationsArgs {
    /// The arms' comparison folders (results/ablation-NAME), in the table's order.
    #[arg(required = true)]
    arms: Vec<PathBuf>,
    /// The comparison every arm changes (results/paper-fixed1); its runs on the arms' seeds.
    #[arg(long)]
    baseline: PathBuf,
    /// Also write the table to this file (default: only standard output).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn runs(dir: &Path) -> Result<Vec<ArmRun>, Error> {
    let path = dir.join("runs.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| {
        Error::Input(format!(
            "cannot read {} ({e}): gather the comparison first (compare --gather {})",
            path.display(),
            dir.display()
        ))
    })?;
    ablation::parse_runs_csv(&text).map_err(|e| Error::Input(format!("{}: {e}", path.display())))
}

fn json(c: &maddpg_e::config::Config) -> serde_json::Value {
    serde_json::to_value(c).expect("a config serialises")
}

/// `maddpg-e ablations`.
pub fn run(args: AblationsArgs) -> Result<i32, Error> {
    let base_req = Request::load(&args.baseline)?;
    let base_runs = runs(&args.baseline)?;
    let mut arms = Vec::new();
    for dir in &args.arms {
        let folder = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let name = match folder.find("ablation-") {
            Some(i) => folder[i + "ablation-".len()..].to_string(),
            None => folder.clone(),
        };
        let req = Request::load(dir)?;
        // The episodes may differ with the preset (a change the column names); the start may not.
        if req.experiment != base_req.experiment {
            return Err(Error::Input(format!(
                "{} runs {}, the baseline {} runs {}: an arm changes the config, not the experiment",
                dir.display(),
                req.experiment,
                args.baseline.display(),
                base_req.experiment
            )));
        }
        let against = if req.preset == base_req.preset {
            base_req.config.clone()
        } else {
            request_base(&req)?
        };
        let sets = ablation::config_change(&json(&against), &json(&req.config));
        let mut change = format!("--preset {}", req.preset);
        for s in sets {
            change += " ";
            change += &s;
        }
        arms.push(Arm {
            name,
            change,
            runs: runs(dir)?,
        });
    }
    let md = ablation::table_md(&args.baseline.display().to_string(), &base_runs, &arms)?;
    print!("{md}");
    if let Some(out) = &args.out {
        let dir = out
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir)
            .map_err(|e| Error::Input(format!("cannot create {}: {e}", dir.display())))?;
        let name = out
            .file_name()
            .ok_or_else(|| Error::Input(format!("--out {} names no file", out.display())))?;
        run::write_atomic(dir, &name.to_string_lossy(), md.as_bytes())?;
    }
    Ok(0)
}
