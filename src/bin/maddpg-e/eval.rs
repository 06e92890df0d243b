//! `maddpg-e eval`: greedy evaluation of a saved model or a scripted team, and its figure.

use std::path::PathBuf;

use clap::Args;

use maddpg_e::config::{Config, ConfigPatch, Start};
use maddpg_e::trainer::Trainer;
use maddpg_e::Error;

use crate::cli::parse_criterion;

#[derive(Args)]
pub struct EvalArgs {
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
}

/// `maddpg-e eval`.
pub fn run(args: EvalArgs) -> Result<i32, Error> {
    let EvalArgs {
        model,
        policy,
        preset,
        sets,
        experiment,
        episodes,
        seed,
        criterion,
        figure,
    } = args;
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
            let ev = maddpg_e::evaluate::evaluate(&cfg, episodes, seed, frames, |sc, _| {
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

/// `cfg` with eval's `--set`s made at once and validated once (as `ConfigArgs::resolve` does),
/// so that fields that bound each other may come in any order.
fn with_sets(cfg: &Config, sets: &[String]) -> Result<Config, Error> {
    let mut patch = ConfigPatch::default();
    for s in sets {
        patch.set(s)?;
    }
    cfg.apply(&patch)
}
