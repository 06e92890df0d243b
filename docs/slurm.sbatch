#!/usr/bin/env bash
# One run of a comparison per Slurm array task: task k runs line k of a `compare --plan` file.
#
#   maddpg-e compare --plan --experiment fixed1 --seeds 1-5 --out results/fixed1 > plan.txt
#   sbatch --array=1-$(wc -l < plan.txt) docs/slurm.sbatch plan.txt
#   maddpg-e compare --gather results/fixed1        # once the array is done (or part of it)
#
# Each line is `maddpg-e train ... --resume --out DIR/<algo>/seed<k>`: a task that hits its time
# limit gets SIGTERM, writes a checkpoint and stops; submitting the same array again continues
# every unfinished run and skips the finished ones.
#SBATCH --job-name=maddpg-e
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
plan=${1:?usage: sbatch --array=1-N docs/slurm.sbatch PLAN_FILE}
line=$(sed -n "${SLURM_ARRAY_TASK_ID:?not in a Slurm array job}p" "$plan")
[ -n "$line" ] || { echo "slurm.sbatch: $plan has no line ${SLURM_ARRAY_TASK_ID}" >&2; exit 2; }
# One thread per run: candle is slower on more for nets this small (see the README).
export RAYON_NUM_THREADS=1
eval "exec $line"
