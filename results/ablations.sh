#!/usr/bin/env bash
# The ablations of docs/RESULTS.md: every interpretation SPEC.md or the task issue had to make,
# run the other way, on fixed1 with the paper preset and report seeds 11-13. One resumable
# comparison per arm in results/ablation-NAME (planned if missing, then `compare --resume`, so
# the script continues where an interrupted sitting stopped). The baseline arm is
# results/paper-fixed1 itself (the same config and seeds), so it is not run again.
#
# Usage (from the repository root, after `cargo build --release --bin maddpg-e`):
#   results/ablations.sh [NAME ...]      # all arms, or the named ones, in this order
#   results/ablations-table.py > results/ablations.md
# ABLATION_SEEDS (default 11-13) and ABLATION_JOBS (default 2) override the seeds and the runs at
# a time; each run is one thread under nice.
set -euo pipefail
SEEDS=${ABLATION_SEEDS:-11-13}
JOBS=${ABLATION_JOBS:-2}
BIN=${MADDPG_E:-target/release/maddpg-e}

# name|preset|algorithms|config changes. Emotion-only changes run MADDPG-E alone (the others do
# not read the emotion config); task changes run MADDPG-E and MADDPG, whose ranking is the
# question (MADDPG-ICM costs 4x a run; it is in the preset arm, which keeps eq. 15 so that only
# the hyperparameters differ from the baseline).
ARMS=(
  "phi0|paper|maddpg-e|--set emotion.phi=0"
  "delta0|paper|maddpg-e|--set emotion.delta=0"
  "omega0|paper|maddpg-e|--set emotion.omega=0"
  "k0|paper|maddpg-e|--set emotion.k=0"
  "touch|paper|maddpg-e,maddpg|--set task.criterion=touch"
  "causal|paper|maddpg-e|--set emotion.timing=causal"
  "rho-unclamped|paper|maddpg-e|--set emotion.rho_min=-100 --set emotion.rho_max=100"
  "individual|paper|maddpg-e,maddpg|--set reward.mode=individual"
  "target-random|paper|maddpg-e,maddpg|--set task.target=random"
  "target-learned|paper|maddpg-e,maddpg|--set task.target=learned"
  "browser-preset|touch|maddpg-e,maddpg-icm,maddpg|--set task.criterion=contain"
)

want=" $* "
for arm in "${ARMS[@]}"; do
  IFS='|' read -r name preset algos sets <<< "$arm"
  [ $# -eq 0 ] || [[ $want == *" $name "* ]] || continue
  dir=results/ablation-$name
  if [ ! -f "$dir/compare.json" ]; then
    # shellcheck disable=SC2086 # $sets is a list of flags
    "$BIN" compare --preset "$preset" --experiment fixed1 --seeds "$SEEDS" --algos "$algos" \
      $sets --out "$dir" --plan > /dev/null
  fi
  echo "ablation $name: $dir"
  nice "$BIN" compare --resume "$dir" --jobs "$JOBS"
done
