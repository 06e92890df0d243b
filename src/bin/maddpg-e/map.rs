//! `maddpg-e map DIR... --out OUT`: issue 30's map from its gathered cells
//! (`results/map-TARGET-REWARD-START`, see `maddpg_e::experiments::map`): `OUT/index.json`
//! (each cell's IQMs and MADDPG-E's probabilities of improvement), `OUT/map.md` (the table
//! docs/RESULTS.md shows) and each cell's reference curves as `OUT/CELL.json`, which the page's
//! panel loads on a click. A cell that has not been gathered yet is named and skipped.

use std::path::PathBuf;

use clap::Args;

use maddpg_e::experiments::{emotion_blocks, map};
use maddpg_e::Error;

use crate::run;

#[derive(Args)]
pub struct MapArgs {
    /// The cells' comparison folders (results/map-*).
    #[arg(required = true)]
    cells: Vec<PathBuf>,
    /// Where the index, the table and the cells' curves go.
    #[arg(long)]
    out: PathBuf,
}

/// `maddpg-e map`.
pub fn run(args: MapArgs) -> Result<i32, Error> {
    let read = |p: PathBuf| {
        std::fs::read_to_string(&p)
            .map_err(|e| Error::Input(format!("cannot read {}: {e}", p.display())))
    };
    let mut cells = Vec::new();
    let mut curves = Vec::new();
    for dir in &args.cells {
        let name = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if map::parse_cell(&name).is_none() {
            return Err(Error::Input(format!(
                "{} is not a map cell (a folder named map-TARGET-REWARD-START: {} x {} x {})",
                dir.display(),
                map::TARGETS.join("|"),
                map::REWARDS.join("|"),
                map::STARTS.join("|")
            )));
        }
        if !dir.join("pairs.csv").exists() {
            eprintln!("map: {} is not gathered yet; skipped", dir.display());
            continue;
        }
        let mut cell = map::cell_json(
            &name,
            &read(dir.join("field.csv"))?,
            &read(dir.join("pairs.csv"))?,
        )?;
        let blocks = dir.join("emotion-blocks.csv");
        if blocks.exists() {
            let runs = emotion_blocks::parse_blocks_csv(&read(blocks.clone())?)
                .map_err(|e| Error::Input(format!("{}: {e}", blocks.display())))?;
            cell["emotion"] = map::emotion_json(&runs);
        }
        curves.push((
            cell["cell"].as_str().unwrap_or("").to_string(),
            dir.join("reference.json"),
        ));
        cells.push(cell);
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| Error::Input(format!("cannot create --out {}: {e}", args.out.display())))?;
    for (cell, reference) in &curves {
        run::write_atomic(
            &args.out,
            &format!("{cell}.json"),
            read(reference.clone())?.as_bytes(),
        )?;
    }
    let index = map::index_json(cells);
    let text = serde_json::to_string_pretty(&index).expect("JSON") + "\n";
    run::write_atomic(&args.out, "index.json", text.as_bytes())?;
    let md = map::map_md(&index, "avg_score")
        + "\n"
        + &map::map_md(&index, "greedy_success")
        + "\n"
        + &map::emotion_md(&index);
    run::write_atomic(&args.out, "map.md", md.as_bytes())?;
    eprintln!(
        "map: {} cells in {}/index.json",
        curves.len(),
        args.out.display()
    );
    Ok(0)
}
