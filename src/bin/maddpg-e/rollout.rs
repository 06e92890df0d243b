//! `maddpg-e rollout`: a scripted episode from JSON, its steps as JSON.

use std::io::Read;

use clap::Args;

use maddpg_e::Error;

#[derive(Args)]
pub struct RolloutArgs {
    #[arg(long)]
    input: String,
}

/// `maddpg-e rollout`.
pub fn run(args: RolloutArgs) -> Result<i32, Error> {
    let RolloutArgs { input } = args;
    let text = if input == "-" {
        let mut s = String::new();
        std::io::stdin().read_to_string(&mut s)?;
        s
    } else {
        std::fs::read_to_string(&input)
            .map_err(|e| Error::Input(format!("cannot read --input {input}: {e}")))?
    };
    let out = maddpg_e::rollout::run_json(&text)?;
    println!(
        "{}",
        serde_json::to_string(&out).expect("rollout output serialises")
    );
    Ok(0)
}
